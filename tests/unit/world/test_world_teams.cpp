// Formation teams in the world model (no DDS): the load rests on the team's
// centre and follows it, a broken formation drops it, a push into the box the
// team holds stays in it (or lands beside it when deflected), and a person can
// put an object into the box.
#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "comuros/scenario/scenario.h"
#include "comuros/world/world.h"

namespace comuros::world {
namespace {

constexpr double kDt = 0.05;

scenario::Scenario formation(const std::string& variant = "") {
  auto loaded = scenario::load(std::string(COMUROS_SOURCE_DIR) + "/scenarios/formation_transport" +
                               (variant.empty() ? "" : "#" + variant));
  if (!loaded) throw std::runtime_error(loaded.error().message);
  return *loaded;
}

// Starts every command at once and steps until all have finished.
std::vector<OpResult> run_all(World& world, const std::vector<Command>& commands, double max_s = 60.0) {
  std::vector<std::optional<OpResult>> results(commands.size());
  for (size_t i = 0; i < commands.size(); ++i) {
    world.command(commands[i], [&results, i](const OpResult& r) { results[i] = r; });
  }
  const double start = world.sim_time();
  for (;;) {
    for (auto& [done, r] : world.take_finished()) done(r);
    bool all = true;
    for (const auto& r : results) all = all && r.has_value();
    if (all || world.sim_time() - start >= max_s) break;
    world.step(kDt);
  }
  std::vector<OpResult> out;
  for (const auto& r : results) out.push_back(r.value_or(OpResult::failure("did not finish")));
  return out;
}

Command move(const std::string& robot, double x, double y) {
  Command c;
  c.robot = robot;
  c.op = Op::kMoveTo;
  c.x = x;
  c.y = y;
  return c;
}

// The team's members to the slots around a centre (leader ahead, the others behind).
std::vector<Command> formation_to(double cx, double cy) {
  return {move("waffle3", cx + 0.3, cy), move("burger1", cx - 0.2, cy + 0.3), move("burger2", cx - 0.2, cy - 0.3)};
}

TEST(WorldTeams, TheLoadRestsOnTheFormationCentreAndMovesWithIt) {
  World world(formation());
  auto team = world.entity("team1");
  ASSERT_TRUE(team);
  EXPECT_EQ(team->kind, "team");
  EXPECT_NEAR(team->x, 2.25, 1e-6);
  EXPECT_NEAR(team->y, -0.5, 1e-6);
  auto box = world.entity("box");
  EXPECT_EQ(box->support, "team1");
  EXPECT_NEAR(box->x, 2.25, 1e-6);
  EXPECT_NEAR(box->z, 0.2, 1e-6);
  for (const OpResult& r : run_all(world, formation_to(2.25, 0.5))) EXPECT_TRUE(r.ok) << r.error;
  box = world.entity("box");
  EXPECT_EQ(box->support, "team1");
  EXPECT_NEAR(box->y, 0.5, 1e-6);
  EXPECT_TRUE(world.take_notes().empty());
}

TEST(WorldTeams, AMemberLeavingItsSlotBreaksTheFormationAndDropsTheLoad) {
  World world(formation());
  ASSERT_TRUE(run_all(world, {move("burger2", 2.05, -1.8)})[0].ok);
  auto box = world.entity("box");
  EXPECT_EQ(box->support, "floor");
  EXPECT_NEAR(box->z, 0.0, 1e-9);
  const auto notes = world.take_notes();
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("formation team1 broke (burger2"), std::string::npos) << notes[0];
}

TEST(WorldTeams, AMoveNeverExceedsItsSpeedLimit) {
  World world(formation());
  Command slow = move("waffle3", 3.55, -0.5);
  slow.speed_mps = 0.2;
  world.command(slow, [](const OpResult&) {});
  world.step(1.0);
  EXPECT_NEAR(world.entity("waffle3")->x, 2.75, 1e-6);
}

TEST(WorldTeams, APushIntoTheBoxStaysInItAndTravelsWithTheTeam) {
  World world(formation());
  for (const OpResult& r : run_all(world, formation_to(2.25, 1.2))) ASSERT_TRUE(r.ok) << r.error;
  Command push;
  push.robot = "x_arm";
  push.op = Op::kPush;
  push.object = "ball";
  push.x = 2.25;
  push.y = 1.2;
  ASSERT_TRUE(run_all(world, {push})[0].ok);
  auto ball = world.entity("ball");
  EXPECT_EQ(ball->support, "box");
  for (const OpResult& r : run_all(world, formation_to(4.0, 0.0))) ASSERT_TRUE(r.ok) << r.error;
  ball = world.entity("ball");
  EXPECT_EQ(ball->support, "box");
  EXPECT_NEAR(ball->x, 4.0, 1e-6);
  EXPECT_NEAR(ball->y, 0.0, 1e-6);
  EXPECT_GT(ball->z, 0.2);
}

TEST(WorldTeams, ADeflectedPushLandsBesideTheBoxAndAPersonCanPutItIn) {
  World world(formation("ball-outside"));
  for (const OpResult& r : run_all(world, formation_to(2.25, 1.2))) ASSERT_TRUE(r.ok) << r.error;
  Command push;
  push.robot = "x_arm";
  push.op = Op::kPush;
  push.object = "ball";
  push.x = 2.25;
  push.y = 1.2;
  ASSERT_TRUE(run_all(world, {push})[0].ok);
  auto ball = world.entity("ball");
  EXPECT_EQ(ball->support, "floor");
  EXPECT_NEAR(ball->y, 0.75, 1e-6);
  ASSERT_EQ(world.fired_disruptions(), std::vector<std::string>{"push-deflected"});

  Command person;
  person.robot = "human";
  person.op = Op::kPlaceOn;
  person.object = "ball";
  person.target = "team1";  // onto the team: into the box it carries
  ASSERT_TRUE(run_all(world, {person})[0].ok);
  EXPECT_EQ(world.entity("ball")->support, "box");
  person.target = "nowhere";
  EXPECT_FALSE(run_all(world, {person})[0].ok);
}

}  // namespace
}  // namespace comuros::world
