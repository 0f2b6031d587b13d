// Formation geometry and the follower's control law (comuros_formation).
#include <gtest/gtest.h>

#include <cmath>

#include "comuros/formation/formation.h"

namespace comuros::formation {
namespace {

scenario::TeamSpec team() {
  scenario::TeamSpec t;
  t.name = "team1";
  t.leader = "lead";
  t.members = {{"lead", {0.3, 0.0}}, {"left", {-0.2, 0.3}}, {"right", {-0.2, -0.3}}};
  return t;
}

TEST(Formation, SlotsTurnWithTheLeadersHeading) {
  auto g = Geometry::from(team());
  ASSERT_TRUE(g);
  const Eigen::Vector2d left = g->slot_position("left", {1.0, 1.0}, M_PI / 2);
  EXPECT_NEAR(left.x(), 1.0 - 0.3, 1e-9);  // (-0.2, 0.3) turned by 90 degrees is (-0.3, -0.2)
  EXPECT_NEAR(left.y(), 1.0 - 0.2, 1e-9);
  const Pose leader{{1.0, 1.3}, M_PI / 2};
  const Eigen::Vector2d centre = g->centre_from("lead", leader);
  EXPECT_NEAR(centre.x(), 1.0, 1e-9);
  EXPECT_NEAR(centre.y(), 1.0, 1e-9);
  EXPECT_NEAR(g->slot_error("left", {{0.7, 0.8}, 0.0}, leader), 0.0, 1e-9);
  EXPECT_NEAR(g->slot_error("left", {{0.7, 0.5}, 0.0}, leader), 0.3, 1e-9);
}

TEST(Formation, ALeaderThatIsNoMemberIsRefused) {
  scenario::TeamSpec t = team();
  t.leader = "stranger";
  auto g = Geometry::from(t);
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().message.find("stranger is not a member"), std::string::npos);
}

TEST(Formation, TheCentreStopsShortOfAnEntityAndExactlyOnAPoint) {
  const Eigen::Vector2d from{0.0, 0.0};
  const Eigen::Vector2d to{2.0, 0.0};
  EXPECT_TRUE(centre_goal(from, to, true, 0.5).isApprox(to));
  EXPECT_TRUE(centre_goal(from, to, false, 0.5).isApprox(Eigen::Vector2d{1.5, 0.0}));
  EXPECT_TRUE(centre_goal({1.8, 0.0}, to, false, 0.5).isApprox(Eigen::Vector2d{1.8, 0.0}));  // already next to it
}

TEST(Formation, TheFollowerAimsAheadOfAMovingSlot) {
  VelocityEstimate v;
  v.add(0.0, {0.0, 0.0});
  v.add(0.5, {0.2, 0.0});
  EXPECT_TRUE(v.velocity().isApprox(Eigen::Vector2d{0.4, 0.0}));
  v.add(0.5, {9.0, 9.0});  // no time passed: ignored
  EXPECT_TRUE(v.velocity().isApprox(Eigen::Vector2d{0.4, 0.0}));
  const FollowerCommand c = follow_slot({0.0, 0.1}, {0.0, 0.0}, v.velocity(), 0.3);
  EXPECT_NEAR(c.error, 0.1, 1e-9);
  EXPECT_TRUE(c.waypoint.isApprox(Eigen::Vector2d{0.12, 0.0}));
}

}  // namespace
}  // namespace comuros::formation
