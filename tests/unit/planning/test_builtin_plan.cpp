// builtin_plan end to end: the paper's canonical experiment (two commands, then
// the green-object replan), infeasible and unknown commands, multi-goal
// commands, allocation, stops and "no change" replans.
#include <gtest/gtest.h>

#include <set>

#include "comuros/planning/builtin.h"
#include "comuros/planning/planner.h"
#include "test_support.h"

namespace comuros::planning {
namespace {

using nlohmann::json;
using testing::find_step;
using testing::fixture;

json plan_or_die(const json& ctx) {
  auto r = builtin_plan(ctx);
  EXPECT_TRUE(r.has_value()) << (r ? "" : r.error().describe());
  return r ? *r : json::object();
}

const json& goal_of(const json& plan, const std::string& id) {
  for (const auto& g : plan["goals"])
    if (g["id"] == id) return g;
  static const json none;
  ADD_FAILURE() << "no goal " << id << " in " << plan.dump(2);
  return none;
}

std::set<std::string> deps(const json& step) {
  std::set<std::string> out;
  for (const auto& d : step["depends_on"]) out.insert(d.get<std::string>());
  return out;
}

TEST(BuiltinPlan, FirstCanonicalCommandIsOneIndependentStep) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["command"] = "waffle go to the bottle";
  json plan = plan_or_die(ctx);
  ASSERT_EQ(plan["goals"].size(), 1u) << plan.dump(2);
  EXPECT_EQ(plan["goals"][0]["id"], "new1");
  EXPECT_EQ(plan["goals"][0]["classification"], "independent");
  ASSERT_EQ(plan["steps"].size(), 1u) << plan.dump(2);
  const json& s = plan["steps"][0];
  EXPECT_EQ(s["id"], "s1");
  EXPECT_EQ(s["kind"], "task");
  EXPECT_EQ(s["assignees"], json::array({"waffle"}));
  EXPECT_EQ(s["task"], "go to bottle");
  EXPECT_TRUE(s["depends_on"].empty());
  EXPECT_EQ(s["resumes"], "");
  EXPECT_EQ(s["goal"], "new1");
  EXPECT_EQ(plan["goals"][0]["steps"], json::array({"s1"}));
}

TEST(BuiltinPlan, SecondCanonicalCommandLeavesBusyWaffleAlone) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["robots"][1]["state"]["busy"] = true;
  ctx["robots"][1]["state"]["current_step"] = "s1";
  ctx["goals"] = json::array({{{"id", "g1"}, {"text", "waffle go to the bottle"}, {"assignees", {"waffle"}}, {"status", "IN_PROGRESS"}}});
  ctx["steps"] = json::array({{{"id", "s1"}, {"goal", "g1"}, {"assignees", {"waffle"}}, {"task", "go to bottle"}, {"status", "IN_PROGRESS"}}});
  ctx["command"] = "robot_dog carry the green object on your back to (4, 0)";
  json plan = plan_or_die(ctx);
  ASSERT_EQ(plan["goals"].size(), 1u) << plan.dump(2);  // g1 untouched
  EXPECT_EQ(plan["goals"][0]["id"], "new1");
  EXPECT_EQ(plan["goals"][0]["classification"], "independent");
  ASSERT_EQ(plan["steps"].size(), 1u) << plan.dump(2);
  EXPECT_EQ(plan["steps"][0]["assignees"], json::array({"robot_dog"}));
  EXPECT_EQ(plan["steps"][0]["task"], "carry green_object to (4,0)");
  EXPECT_EQ(plan["steps"][0]["kind"], "task");
}

TEST(BuiltinPlan, PaperPhrasingOfTheCarryCommand) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["command"] = "quadruped carry the green object that is already kept on your back to (4, 0)";
  json plan = plan_or_die(ctx);
  ASSERT_EQ(plan["steps"].size(), 1u) << plan.dump(2);
  EXPECT_EQ(plan["steps"][0]["assignees"], json::array({"robot_dog"}));
  EXPECT_EQ(plan["steps"][0]["task"], "carry green_object to (4,0)");
}

class CanonicalReplan : public ::testing::Test {
 protected:
  void SetUp() override {
    ctx_ = fixture("hardware_experiment_context.json");
    plan_ = plan_or_die(ctx_);
  }
  const json& step(const std::string& robot, const std::string& task) {
    const json* s = find_step(plan_, robot, task);
    if (s == nullptr) {
      ADD_FAILURE() << "no step '" << task << "' for " << robot << " in " << plan_.dump(2);
      static const json none = {{"id", "?"}, {"depends_on", json::array()}};
      return none;
    }
    return *s;
  }
  json ctx_, plan_;
};

TEST_F(CanonicalReplan, HasExactlyTheExpectedSteps) {
  ASSERT_EQ(plan_["steps"].size(), 8u) << plan_.dump(2);
  EXPECT_EQ(plan_["steps"][0]["kind"], "stop");
  EXPECT_EQ(plan_["steps"][0]["assignees"], json::array({"robot_dog"}));
  EXPECT_EQ(plan_["steps"][1]["kind"], "stop");
  EXPECT_EQ(plan_["steps"][1]["assignees"], json::array({"waffle"}));
  step("robot_dog", "sit");
  step("waffle", "go to green_object, then pick green_object");
  step("waffle", "go to robot_dog, then place green_object on robot_dog");
  step("robot_dog", "stand");
  step("robot_dog", "resume carry green_object to (4,0)");
  step("waffle", "resume go to bottle");
  std::set<std::string> ids;
  for (const auto& s : plan_["steps"]) ids.insert(s["id"].get<std::string>());
  EXPECT_EQ(ids, (std::set<std::string>{"s1", "s2", "s3", "s4", "s5", "s6", "s7", "s8"}));
}

TEST_F(CanonicalReplan, DependencyStructureIsThePartialOrder) {
  const json& stop_dog = step("robot_dog", "stop");
  const json& stop_waffle = step("waffle", "stop");
  const json& sit = step("robot_dog", "sit");
  const json& pick = step("waffle", "go to green_object, then pick green_object");
  const json& place = step("waffle", "go to robot_dog, then place green_object on robot_dog");
  const json& stand = step("robot_dog", "stand");
  const json& carry = step("robot_dog", "resume carry green_object to (4,0)");
  const json& bottle = step("waffle", "resume go to bottle");
  EXPECT_TRUE(stop_dog["depends_on"].empty());
  EXPECT_TRUE(stop_waffle["depends_on"].empty());
  EXPECT_EQ(deps(sit), (std::set<std::string>{stop_dog["id"]}));
  EXPECT_EQ(deps(pick), (std::set<std::string>{stop_waffle["id"]}));
  EXPECT_EQ(deps(place), (std::set<std::string>{pick["id"], sit["id"]}));  // sit before place
  EXPECT_EQ(deps(stand), (std::set<std::string>{place["id"]}));            // stand after place
  EXPECT_EQ(deps(carry), (std::set<std::string>{stand["id"]}));            // resume carry after stand
  EXPECT_EQ(deps(bottle), (std::set<std::string>{place["id"]}));           // only waffle's own previous step
}

TEST_F(CanonicalReplan, ResumesAndGoals) {
  EXPECT_EQ(step("robot_dog", "resume carry green_object to (4,0)")["resumes"], "g2");
  EXPECT_EQ(step("waffle", "resume go to bottle")["resumes"], "g1");
  EXPECT_EQ(step("waffle", "go to robot_dog, then place green_object on robot_dog")["resumes"], "");
  EXPECT_EQ(step("waffle", "go to robot_dog, then place green_object on robot_dog")["goal"], "g2");
  EXPECT_EQ(step("waffle", "resume go to bottle")["goal"], "g1");
  ASSERT_EQ(plan_["goals"].size(), 2u);
  const json& g1 = goal_of(plan_, "g1");
  const json& g2 = goal_of(plan_, "g2");
  EXPECT_EQ(g2["classification"], "sequential");
  EXPECT_EQ(g1["classification"], "sequential");  // waits for the dog's recovery
  auto contains = [](const json& list, const json& id) {
    for (const auto& x : list)
      if (x == id) return true;
    return false;
  };
  EXPECT_TRUE(contains(g2["steps"], step("robot_dog", "sit")["id"]));
  EXPECT_TRUE(contains(g2["steps"], step("waffle", "go to green_object, then pick green_object")["id"]));
  EXPECT_TRUE(contains(g1["steps"], step("waffle", "resume go to bottle")["id"]));
  EXPECT_FALSE(contains(g1["steps"], step("robot_dog", "sit")["id"]));
  EXPECT_NE(plan_["message"].get<std::string>().find("e1"), std::string::npos);
}

// Time is measured by bench/bench_planner (figures, not assertions); here
// the search effort, which does not depend on the machine.
TEST_F(CanonicalReplan, SearchIsSmallAndDeterministic) {
  PlanStats stats;
  auto world = load_world(ctx_, true);
  ASSERT_TRUE(world.has_value());
  json again = plan_world(*world, &stats);
  EXPECT_EQ(again, plan_);
  EXPECT_FALSE(stats.node_limit_hit);
  EXPECT_LT(stats.expanded, 2000u);
}

TEST(BuiltinPlan, IrrelevantReplanKeepsRobotsGoing) {
  json ctx = fixture("hardware_experiment_context.json");
  // The object is still on the dog: nothing changes for anyone.
  ctx["events"] = json::array({{{"id", "e2"}, {"source", "burger"}, {"text", "it stopped raining"}, {"observation", nullptr}}});
  json plan = plan_or_die(ctx);
  EXPECT_TRUE(plan["steps"].empty()) << plan.dump(2);
  for (const auto& g : plan["goals"]) {
    EXPECT_NE(g["classification"], "infeasible");
    EXPECT_NE(g["reason"].get<std::string>().find("continues"), std::string::npos) << g.dump();
  }
}

// A replan reconsiders the unfinished goals, but not those the task manager gave up
// (the user was told they cannot be done): "waffle go to the bottle" failed too
// often, so a later event does not bring it back; without the mark it would.
TEST(BuiltinPlan, AReplanLeavesGoalsGivenUp) {
  json ctx = fixture("hardware_experiment_context.json");
  ctx["goals"] = json::array({{{"id", "g1"}, {"text", "waffle go to the bottle"}, {"assignees", {"waffle"}}, {"status", "FAILED"}}});
  ctx["steps"] = json::array();
  ctx["events"] = json::array({{{"id", "e2"}, {"source", "burger"}, {"text", "it stopped raining"}, {"observation", nullptr}}});
  const json retried = plan_or_die(ctx);
  ASSERT_FALSE(retried["steps"].empty()) << "a failed goal is retried: " << retried.dump(2);
  ctx["goals"][0]["given_up"] = true;
  const json left = plan_or_die(ctx);
  EXPECT_TRUE(left["steps"].empty()) << left.dump(2);
  for (const auto& g : left["goals"]) EXPECT_NE(g["id"], "g1") << left.dump(2);
}

TEST(BuiltinPlan, InfeasiblePickNamesTheArm) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["command"] = "burger pick the bottle";
  json plan = plan_or_die(ctx);
  ASSERT_EQ(plan["goals"].size(), 1u);
  EXPECT_EQ(plan["goals"][0]["classification"], "infeasible");
  std::string reason = plan["goals"][0]["reason"];
  EXPECT_NE(reason.find("burger"), std::string::npos) << reason;
  EXPECT_NE(reason.find("arm"), std::string::npos) << reason;
  EXPECT_TRUE(plan["steps"].empty());
  EXPECT_NE(plan["message"].get<std::string>().find("arm"), std::string::npos);
}

TEST(BuiltinPlan, UnknownObjectIsInfeasibleWithItsName) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["command"] = "waffle pick the cup";
  json plan = plan_or_die(ctx);
  ASSERT_EQ(plan["goals"].size(), 1u);
  EXPECT_EQ(plan["goals"][0]["classification"], "infeasible");
  EXPECT_EQ(plan["goals"][0]["reason"], "unknown object 'cup'");
}

TEST(BuiltinPlan, NotUnderstoodListsTheVerbs) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["command"] = "waffle dance";
  json plan = plan_or_die(ctx);
  ASSERT_EQ(plan["goals"].size(), 1u);
  EXPECT_EQ(plan["goals"][0]["classification"], "infeasible");
  std::string reason = plan["goals"][0]["reason"];
  EXPECT_NE(reason.find("'dance'"), std::string::npos) << reason;
  EXPECT_NE(reason.find("carry ... to"), std::string::npos) << reason;
}

TEST(BuiltinPlan, MultiGoalCommandIsSplit) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["command"] = "waffle go to the bottle and burger go to home";
  json plan = plan_or_die(ctx);
  ASSERT_EQ(plan["goals"].size(), 2u) << plan.dump(2);
  EXPECT_EQ(plan["goals"][0]["id"], "new1");
  EXPECT_EQ(plan["goals"][0]["text"], "waffle go to the bottle");
  EXPECT_EQ(plan["goals"][1]["id"], "new2");
  EXPECT_EQ(plan["goals"][1]["text"], "burger go to home");
  ASSERT_NE(find_step(plan, "waffle", "go to bottle"), nullptr) << plan.dump(2);
  ASSERT_NE(find_step(plan, "burger", "go to home"), nullptr) << plan.dump(2);
  EXPECT_EQ(find_step(plan, "burger", "go to home")->at("goal"), "new2");
  EXPECT_TRUE(find_step(plan, "burger", "go to home")->at("depends_on").empty());
  EXPECT_EQ(plan["goals"][1]["classification"], "independent");
}

TEST(BuiltinPlan, MixedFeasibleAndInfeasibleGoals) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["command"] = "waffle go to home and burger pick the bottle";
  json plan = plan_or_die(ctx);
  ASSERT_EQ(plan["goals"].size(), 2u);
  EXPECT_EQ(plan["goals"][0]["classification"], "independent");
  EXPECT_EQ(plan["goals"][1]["classification"], "infeasible");
  EXPECT_EQ(plan["steps"].size(), 1u);
}

TEST(BuiltinPlan, UnnamedRobotIsAllocatedByCapability) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["command"] = "pick the bottle";
  json plan = plan_or_die(ctx);
  ASSERT_EQ(plan["steps"].size(), 1u) << plan.dump(2);
  EXPECT_EQ(plan["steps"][0]["assignees"], json::array({"waffle"}));
  EXPECT_EQ(plan["steps"][0]["task"], "go to bottle, then pick bottle");
}

TEST(BuiltinPlan, SequenceOfClausesBecomesMilestones) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["command"] = "burger go to the bottle, then go to home";
  json plan = plan_or_die(ctx);
  ASSERT_EQ(plan["goals"].size(), 1u) << plan.dump(2);
  ASSERT_EQ(plan["steps"].size(), 1u) << plan.dump(2);
  EXPECT_EQ(plan["steps"][0]["task"], "go to bottle, then go to home");
}

TEST(BuiltinPlan, BusyRobotGetsAStopFirst) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["robots"][1]["state"]["busy"] = true;
  ctx["robots"][1]["state"]["current_step"] = "s1";
  ctx["steps"] = json::array({{{"id", "s1"}, {"assignees", {"waffle"}}, {"task", "go to bottle"}, {"status", "IN_PROGRESS"}}});
  ctx["command"] = "waffle go home";
  json plan = plan_or_die(ctx);
  ASSERT_EQ(plan["steps"].size(), 2u) << plan.dump(2);
  EXPECT_EQ(plan["steps"][0]["kind"], "stop");
  EXPECT_EQ(plan["steps"][1]["task"], "go to home");
  EXPECT_EQ(plan["steps"][1]["depends_on"], json::array({plan["steps"][0]["id"]}));
}

TEST(BuiltinPlan, ExplicitStopCommand) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["command"] = "robot dog, stop";
  json plan = plan_or_die(ctx);
  ASSERT_EQ(plan["steps"].size(), 1u) << plan.dump(2);
  EXPECT_EQ(plan["steps"][0]["kind"], "stop");
  EXPECT_EQ(plan["steps"][0]["assignees"], json::array({"robot_dog"}));
}

TEST(BuiltinPlan, BusStopIsNotAStop) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["command"] = "waffle go to the bus stop";
  json plan = plan_or_die(ctx);
  ASSERT_EQ(plan["goals"].size(), 1u);
  EXPECT_EQ(plan["goals"][0]["classification"], "infeasible");
  EXPECT_EQ(plan["goals"][0]["reason"], "unknown target 'bus stop'");
  EXPECT_TRUE(plan["steps"].empty());
}

TEST(BuiltinPlan, UnavailableRobotGetsNothing) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["robots"][1]["state"]["available"] = false;
  ctx["command"] = "pick the bottle";
  json plan = plan_or_die(ctx);
  EXPECT_EQ(plan["goals"][0]["classification"], "infeasible");
  EXPECT_NE(plan["goals"][0]["reason"].get<std::string>().find("waffle is not available"), std::string::npos)
      << plan["goals"][0]["reason"];
  ctx["command"] = "waffle go to home";
  plan = plan_or_die(ctx);
  EXPECT_EQ(plan["goals"][0]["reason"], "waffle is not available");
}

TEST(BuiltinPlan, GoalOfALostRobotGoesToAnotherUnlessTheTextNamesIt) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["robots"][1]["state"]["available"] = false;  // waffle lost mid-goal
  ctx["events"] = json::array({{{"id", "lost1"}, {"source", "task_manager"}, {"text", "robot waffle is lost"}, {"observation", nullptr}}});
  ctx["goals"] = json::array({{{"id", "g1"}, {"text", "go to the bottle"}, {"assignees", {"waffle"}}, {"status", "IN_PROGRESS"}}});
  ctx["steps"] = json::array({{{"id", "s1"}, {"goal", "g1"}, {"assignees", {"waffle"}}, {"task", "go to bottle"}, {"status", "FAILED"}}});
  json plan = plan_or_die(ctx);
  EXPECT_NE(goal_of(plan, "g1")["classification"], "infeasible") << plan.dump(2);
  ASSERT_EQ(plan["steps"].size(), 1u) << plan.dump(2);
  EXPECT_NE(plan["steps"][0]["assignees"], json::array({"waffle"})) << plan.dump(2);
  EXPECT_NE(plan["steps"][0]["task"].get<std::string>().find("go to bottle"), std::string::npos) << plan.dump(2);

  ctx["goals"][0]["text"] = "waffle go to the bottle";  // the user asked for waffle itself
  plan = plan_or_die(ctx);
  EXPECT_EQ(goal_of(plan, "g1")["classification"], "infeasible") << plan.dump(2);
  EXPECT_EQ(goal_of(plan, "g1")["reason"], "waffle is not available");
}

TEST(BuiltinPlan, NoSubstringMatchingOfRobotNames) {
  json ctx = fixture("drones_context.json");
  ctx["command"] = "drone_with_arm go to the dock";
  json plan = plan_or_die(ctx);
  ASSERT_EQ(plan["steps"].size(), 1u) << plan.dump(2);
  EXPECT_EQ(plan["steps"][0]["assignees"], json::array({"drone_with_arm"}));
  ctx["command"] = "drone go to the dock";
  plan = plan_or_die(ctx);
  ASSERT_EQ(plan["steps"].size(), 1u) << plan.dump(2);
  EXPECT_EQ(plan["steps"][0]["assignees"], json::array({"drone"}));
  ctx["command"] = "dron go to the dock";
  plan = plan_or_die(ctx);
  EXPECT_EQ(plan["goals"][0]["reason"].get<std::string>().rfind("unknown robot 'dron' (the robots here are: ", 0), 0u) << plan.dump(2);
}

TEST(BuiltinPlan, NodeLimitGivesAClearReason) {
  json ctx = fixture("hardware_experiment_context.json");
  ctx["planner"] = {{"node_limit", 2}};
  json plan = plan_or_die(ctx);
  // The recovery needs more than 2 expansions; waffle's own goal alone does not.
  EXPECT_EQ(goal_of(plan, "g2")["classification"], "infeasible");
  EXPECT_NE(goal_of(plan, "g2")["reason"].get<std::string>().find("search limit of 2 nodes"), std::string::npos)
      << plan.dump(2);
  EXPECT_NE(goal_of(plan, "g1")["classification"], "infeasible");
}

TEST(BuiltinPlan, HeavyObjectCannotBePicked) {
  json ctx = fixture("hardware_experiment_world.json");
  ctx["objects"][1]["mass_kg"] = 2.0;
  ctx["command"] = "waffle pick the bottle";
  json plan = plan_or_die(ctx);
  EXPECT_EQ(plan["goals"][0]["classification"], "infeasible");
  EXPECT_NE(plan["goals"][0]["reason"].get<std::string>().find("too heavy"), std::string::npos) << plan.dump(2);
}

TEST(BuiltinPlan, EmptyCommandWithoutEvents) {
  json ctx = fixture("hardware_experiment_world.json");
  json plan = plan_or_die(ctx);
  EXPECT_TRUE(plan["goals"].empty());
  EXPECT_TRUE(plan["steps"].empty());
  EXPECT_FALSE(plan["message"].get<std::string>().empty());
}

}  // namespace
}  // namespace comuros::planning
