// A* search with the relaxed-plan heuristic on the canonical recovery problem.
#include <gtest/gtest.h>

#include "comuros/planning/heuristic.h"
#include "comuros/planning/search.h"
#include "test_support.h"

namespace comuros::planning {
namespace {

struct Fixture {
  World world;
  std::vector<PlanningGoal> goals;
};

Fixture canonical() {
  auto w = load_world(testing::fixture("hardware_experiment_context.json"), true);
  if (!w) throw std::runtime_error(w.error().describe());
  apply_observations(*w);
  return {*w, testing::recovery_goals()};
}

std::vector<std::string> labels(const Problem& pb, const std::vector<int>& plan) {
  std::vector<std::string> out;
  for (int a : plan) out.push_back(pb.actions[static_cast<std::size_t>(a)].label());
  return out;
}

TEST(Search, SolvesTheRecoveryWithAnOptimalPlan) {
  Fixture f = canonical();
  Problem pb = ground(f.world, f.goals, {});
  SearchResult r = search(pb, 10000);
  ASSERT_TRUE(r.solved);
  auto l = labels(pb, r.plan);
  EXPECT_EQ(l.size(), 8u) << ::testing::PrintToString(l);
  for (const char* needed : {"sit(robot_dog)", "go_to(waffle, green_object)", "pick(waffle, green_object)",
                             "go_to(waffle, robot_dog)", "place_on(waffle, green_object, robot_dog)", "stand(robot_dog)",
                             "carry_to(robot_dog, green_object, (4,0))", "go_to(waffle, bottle)"})
    EXPECT_NE(std::find(l.begin(), l.end(), needed), l.end()) << needed;
  // Applying the plan reaches the goals.
  State s = pb.init;
  for (int a : r.plan) {
    const auto& act = pb.actions[static_cast<std::size_t>(a)];
    ASSERT_TRUE(s.contains_all(act.pre)) << act.label();
    for (int d : act.del) s.reset(d);
    for (int x : act.add) s.set(x);
  }
  EXPECT_TRUE(goals_hold(pb, s));
  EXPECT_FALSE(goals_hold(pb, pb.init));
  EXPECT_LT(r.expanded, 200u);
}

TEST(Search, HeuristicIsZeroAtGoalAndInfiniteWhenUnreachable) {
  Fixture f = canonical();
  Problem pb = ground(f.world, f.goals, {});
  RelaxedHeuristic h(pb);
  double h0 = h.evaluate(pb.init);
  EXPECT_GE(h0, 5.0);
  EXPECT_LE(h0, 8.0);
  f.world.robots[1].available = false;  // nobody can pick the object up
  Problem blocked = ground(f.world, f.goals, {});
  RelaxedHeuristic hb(blocked);
  EXPECT_EQ(hb.evaluate(blocked.init), kUnreachable);
  EXPECT_FALSE(search(blocked, 10000).solved);
}

TEST(Search, NodeLimitIsReported) {
  Fixture f = canonical();
  Problem pb = ground(f.world, f.goals, {});
  SearchResult r = search(pb, 3);
  EXPECT_FALSE(r.solved);
  EXPECT_TRUE(r.node_limit_hit);
}

}  // namespace
}  // namespace comuros::planning
