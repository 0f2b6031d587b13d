// The paper's scenarios planned offline (builtin planner) through the task
// manager's own planning round: prompt context, plan reader and verifier.
#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

#include "comuros/planning/builtin.h"
#include "comuros/scenario/scenario.h"
#include "comuros/task_manager/belief.h"
#include "comuros/task_manager/brain.h"
#include "comuros/task_manager/planning_input.h"
#include "comuros/text.h"

namespace comuros::task_manager {
namespace {

using nlohmann::json;

Expected<LlmReply> builtin(const LlmRequest& request) {
  LlmReply reply;
  auto plan = planning::builtin_plan(json::parse(request.context_json()));
  reply.ok(plan.has_value());
  if (plan) reply.content(plan->dump());
  else reply.error(plan.error().message);
  return reply;
}

struct Planned {
  PlanningRound round;
  std::vector<std::string> lines;  // "robot: task" in step order
};

Planned plan_for(const scenario::Scenario& scenario, Belief& belief, Mission& mission, const std::string& command) {
  const Planner planner(scenario, BrainOptions{});
  PlanningInput input = make_planning_input(scenario, belief, mission, nullptr, command, json::array());
  Planned out{planner.run(input, mission_view(mission), builtin), {}};
  for (const ProposedStep& s : out.round.plan.steps) {
    out.lines.push_back((s.assignees.empty() ? std::string("?") : s.assignees.front()) + ": " +
                        (s.kind == STEP_STOP ? std::string("STOP") : s.task));
  }
  return out;
}

std::string dump(const Planned& p) {
  std::string out = p.round.plan.message + "\n";
  for (const auto& l : p.lines) out += "  " + l + "\n";
  for (const auto& e : p.round.problems) out += "  problem: " + e + "\n";
  return out;
}

scenario::Scenario load(const std::string& spec) {
  auto loaded = scenario::load(std::string(COMUROS_SOURCE_DIR) + "/scenarios/" + spec);
  if (!loaded) throw std::runtime_error(loaded.error().message);
  return *loaded;
}

TEST(ScenarioPlans, HospitalHungerIsASequentialDeliveryByThreeRobots) {
  const auto hospital = load("hospital");
  Belief belief(hospital, true);
  Mission mission;
  Planned p = plan_for(hospital, belief, mission, "I am hungry");
  ASSERT_TRUE(p.round.valid()) << dump(p);
  ASSERT_EQ(p.round.plan.goals.size(), 1u) << dump(p);
  EXPECT_EQ(p.round.plan.goals[0].classification, "sequential");
  EXPECT_NE(p.round.plan.message.find("I take 'I am hungry' to mean: place the plate on the bed table"), std::string::npos)
      << dump(p);
  const std::vector<std::string> expected{"chef_arm: take plate from kitchen_counter",
                                          "robot_dog: go to chef_arm, then sit",
                                          "chef_arm: place plate on robot_dog",
                                          "robot_dog: stand, then go to helper_arm, then sit",
                                          "helper_arm: take plate from robot_dog, then place plate on bed_table"};
  EXPECT_EQ(p.lines, expected) << dump(p);
}

TEST(ScenarioPlans, NoRobotCanSoThePersonIsAsked) {
  const auto hospital = load("hospital");
  Belief belief(hospital, true);
  RobotState dog;
  dog.robot("robot_dog");
  dog.available(false);
  belief.on_robot_state(dog);
  Mission mission;
  Planned p = plan_for(hospital, belief, mission, "place the plate on the bed table");
  ASSERT_TRUE(p.round.valid()) << dump(p);
  ASSERT_EQ(p.round.plan.steps.size(), 1u) << dump(p);
  EXPECT_EQ(p.round.plan.steps[0].kind, STEP_HUMAN);
  EXPECT_EQ(p.round.plan.steps[0].assignees, std::vector<std::string>{"human"});
  EXPECT_EQ(p.round.plan.steps[0].task, "put plate on bed_table");
}
TEST(ScenarioPlans, HospitalChangeOfMindWithdrawsTheGoalAndBringsThePlateBack) {
  const auto hospital = load("hospital");
  Belief belief(hospital, true);
  Mission mission;
  Planned first = plan_for(hospital, belief, mission, "I am hungry");
  ASSERT_TRUE(first.round.valid()) << dump(first);
  const auto ids = mission.apply(first.round.plan, "c1", false);
  ASSERT_EQ(ids.size(), 5u);
  // Mid-way: the plate is loaded, the dog carries it (step 4).
  for (size_t i = 0; i < 3; ++i) {
    mission.mark_dispatched(ids[i]);
    const Step* step = mission.step(ids[i]);
    mission.on_status(ids[i], step->assignees.front(), TASK_COMPLETED, "");
  }
  mission.mark_dispatched(ids[3]);
  mission.on_status(ids[3], "robot_dog", TASK_IN_PROGRESS, "");
  RobotState dog;
  dog.robot("robot_dog");
  dog.available(true);
  Pose2D pose;
  pose.x(2.5);
  dog.pose(pose);
  dog.carrying({"plate"});
  belief.on_robot_state(dog);

  Planned p = plan_for(hospital, belief, mission, "I don't want it anymore");
  ASSERT_TRUE(p.round.valid()) << dump(p);
  EXPECT_EQ(p.round.plan.cancel_goals, std::vector<std::string>{mission.goals().front().id}) << dump(p);
  const std::vector<std::string> expected{"robot_dog: STOP", "robot_dog: carry plate to kitchen_counter"};
  EXPECT_EQ(p.lines, expected) << dump(p);
}

std::string members(const ProposedStep& step) { return text::join(step.assignees, "+"); }

TEST(ScenarioPlans, FormationBringsTheBoxTheArmPushesTheBallInTheTeamDelivers) {
  const auto formation = load("formation_transport");
  Belief belief(formation, true);
  Mission mission;
  Planned p = plan_for(formation, belief, mission, "Deliver the blue ball to (4, 0)");
  ASSERT_TRUE(p.round.valid()) << dump(p);
  ASSERT_EQ(p.round.plan.goals.size(), 1u) << dump(p);
  EXPECT_EQ(p.round.plan.goals[0].classification, "coordinated") << dump(p);
  ASSERT_EQ(p.round.plan.steps.size(), 3u) << dump(p);
  const auto& steps = p.round.plan.steps;
  EXPECT_EQ(members(steps[0]), "burger1+burger2+waffle3") << dump(p);
  EXPECT_EQ(steps[0].task, "go to x_arm");
  EXPECT_EQ(members(steps[1]), "x_arm");
  EXPECT_EQ(steps[1].task, "push ball into team1");
  EXPECT_EQ(members(steps[2]), "burger1+burger2+waffle3");
  EXPECT_EQ(steps[2].task, "carry ball to (4,0)");
  EXPECT_EQ(steps[1].depends_on, std::vector<std::string>{steps[0].id});
  EXPECT_EQ(steps[2].depends_on, std::vector<std::string>{steps[1].id});
}

TEST(ScenarioPlans, BallOutsideTheBoxNoRobotCanReachItSoThePersonPutsItIn) {
  const auto formation = load("formation_transport#ball-outside");
  Belief belief(formation, true);
  Mission mission;
  Planned first = plan_for(formation, belief, mission, "Deliver the blue ball to (4, 0)");
  ASSERT_TRUE(first.round.valid()) << dump(first);
  const auto ids = mission.apply(first.round.plan, "c1", false);
  ASSERT_EQ(ids.size(), 3u);
  mission.mark_dispatched(ids[0]);
  for (const char* member : {"burger1", "burger2", "waffle3"}) mission.on_status(ids[0], member, TASK_COMPLETED, "");
  mission.mark_dispatched(ids[1]);
  mission.on_status(ids[1], "x_arm", TASK_FAILED, "ball did not land in box");
  // The formation is next to the arm; the camera saw the ball on the floor, outside the box.
  for (const auto& [name, x, y] : {std::tuple{"waffle3", 2.55, 1.2}, {"burger1", 2.05, 1.5}, {"burger2", 2.05, 0.9}}) {
    RobotState state;
    state.robot(name);
    state.available(true);
    Pose2D pose;
    pose.x(x);
    pose.y(y);
    state.pose(pose);
    state.carrying({"box"});
    belief.on_robot_state(state);
  }
  Observation seen;
  seen.object("ball");
  seen.relation("outside");
  seen.support("floor");
  seen.has_position(true);
  seen.x(2.25);
  seen.y(0.75);
  belief.on_observations({seen});
  const PlanningInput input = make_planning_input(formation, belief, mission, nullptr, "",
                                                  json::array({{{"id", "e1"}, {"source", "x_arm"},
                                                                {"text", "ball has not fallen into box"}}}));
  const Planner planner(formation, BrainOptions{});
  PlanningRound round = planner.run(input, mission_view(mission), builtin);
  ASSERT_TRUE(round.valid()) << round.plan.message;
  ASSERT_EQ(round.plan.steps.size(), 2u) << round.plan.message;
  EXPECT_EQ(round.plan.steps[0].kind, STEP_HUMAN) << round.plan.message;
  EXPECT_EQ(round.plan.steps[0].task, "put ball on team1");
  EXPECT_EQ(members(round.plan.steps[1]), "burger1+burger2+waffle3");
  EXPECT_EQ(round.plan.steps[1].task, "resume carry ball to (4,0)") << round.plan.message;
}

}  // namespace
}  // namespace comuros::task_manager
