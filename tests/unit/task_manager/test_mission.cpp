#include <gtest/gtest.h>

#include "comuros/task_manager/mission.h"

namespace comuros::task_manager {
namespace {

ProposedStep step(std::string id, std::string robot, std::string task, std::vector<std::string> deps = {},
                  std::string goal = "new1", StepKind kind = STEP_TASK, std::string resumes = "") {
  ProposedStep s;
  s.id = std::move(id);
  s.assignees = {std::move(robot)};
  s.task = std::move(task);
  s.depends_on = std::move(deps);
  s.goal = std::move(goal);
  s.kind = kind;
  s.resumes = std::move(resumes);
  return s;
}

ProposedPlan single(const std::string& robot, const std::string& task) {
  ProposedPlan plan;
  plan.goals.push_back({"new1", robot + " " + task, "independent", "", {"s1"}});
  plan.steps.push_back(step("s1", robot, task));
  return plan;
}

TEST(Mission, IndependentGoalsRunInParallel) {
  Mission mission;
  mission.apply(single("waffle", "go to bottle"), "c1", false);
  mission.apply(single("robot_dog", "walk to (4,0)"), "c2", false);
  const auto ready = mission.ready_steps();
  ASSERT_EQ(ready.size(), 2u);
  EXPECT_EQ(mission.goals().size(), 2u);
  EXPECT_EQ(mission.goals()[0].id, "g1");
  EXPECT_EQ(mission.goals()[1].origin, "c2");
}

TEST(Mission, SequentialStepWaitsForItsOwnDependencyNotForAnUnrelatedRobot) {
  Mission mission;
  mission.apply(single("burger", "go to home"), "c0", false);
  ProposedPlan plan;
  plan.goals.push_back({"new1", "load the dog", "sequential", "", {"s1", "s2"}});
  plan.steps.push_back(step("s1", "robot_dog", "sit"));
  plan.steps.push_back(step("s2", "waffle", "place green_object on robot_dog", {"s1"}));
  const auto ids = mission.apply(plan, "c1", false);
  for (const auto& id : mission.ready_steps()) mission.mark_dispatched(id);
  // Burger finishing must not advance the dog/waffle sequence (a defect of the original).
  ASSERT_TRUE(mission.on_status("t1", "burger", TASK_COMPLETED, ""));
  EXPECT_TRUE(mission.ready_steps().empty());
  ASSERT_TRUE(mission.on_status(ids[0], "robot_dog", TASK_IN_PROGRESS, ""));
  EXPECT_TRUE(mission.ready_steps().empty());
  ASSERT_TRUE(mission.on_status(ids[0], "robot_dog", TASK_COMPLETED, ""));
  EXPECT_EQ(mission.ready_steps(), std::vector<std::string>{ids[1]});
}

TEST(Mission, StatusFromANonAssigneeIsIgnored) {
  Mission mission;
  mission.apply(single("waffle", "go to bottle"), "c1", false);
  mission.mark_dispatched("t1");
  EXPECT_FALSE(mission.on_status("t1", "burger", TASK_COMPLETED, ""));
  EXPECT_EQ(mission.step("t1")->state, TASK_PENDING);
  EXPECT_FALSE(mission.on_status("t1", "waff", TASK_COMPLETED, ""));  // no substring matching
}

TEST(Mission, BusyRobotGetsNoSecondTaskButStopsGoAtOnce) {
  Mission mission;
  mission.apply(single("waffle", "go to bottle"), "c1", false);
  mission.mark_dispatched("t1");
  mission.on_status("t1", "waffle", TASK_IN_PROGRESS, "");
  ProposedPlan replan;
  replan.goals.push_back({"g1", "waffle go to bottle", "sequential", "", {"s1", "s2"}});
  replan.steps.push_back(step("s1", "waffle", "stop", {}, "g1", STEP_STOP));
  replan.steps.push_back(step("s2", "waffle", "resume go to bottle", {"s1"}, "g1", STEP_TASK, "g1"));
  const auto ids = mission.apply(replan, "e1", true);
  EXPECT_EQ(mission.ready_steps(), std::vector<std::string>{ids[0]});
}

TEST(Mission, InterruptedWorkCompletesWhenItsResumptionCompletes) {
  Mission mission;
  mission.apply(single("robot_dog", "carry green_object to (4,0)"), "c1", false);
  mission.mark_dispatched("t1");
  mission.on_status("t1", "robot_dog", TASK_IN_PROGRESS, "");
  ProposedPlan replan;
  replan.goals.push_back({"g1", "robot_dog carry", "sequential", "", {}});
  replan.steps.push_back(step("s1", "robot_dog", "stop", {}, "g1", STEP_STOP));
  replan.steps.push_back(step("s2", "robot_dog", "sit", {"s1"}, "g1"));
  replan.steps.push_back(step("s3", "robot_dog", "resume carry green_object to (4,0)", {"s2"}, "g1", STEP_TASK, "g1"));
  const auto ids = mission.apply(replan, "e1", true);
  mission.mark_dispatched(ids[0]);
  mission.on_status("t1", "robot_dog", TASK_INTERRUPTED, "stopped");
  EXPECT_EQ(mission.goal_state("g1"), TASK_INTERRUPTED);
  EXPECT_FALSE(mission.robot_busy("robot_dog"));
  mission.on_status(ids[0], "robot_dog", TASK_COMPLETED, "");
  ASSERT_EQ(mission.ready_steps(), std::vector<std::string>{ids[1]});
  mission.mark_dispatched(ids[1]);
  mission.on_status(ids[1], "robot_dog", TASK_COMPLETED, "");
  mission.mark_dispatched(ids[2]);
  mission.on_status(ids[2], "robot_dog", TASK_IN_PROGRESS, "");
  EXPECT_EQ(mission.goal_state("g1"), TASK_IN_PROGRESS);
  EXPECT_EQ(mission.step("t1")->state, TASK_INTERRUPTED);
  mission.on_status(ids[2], "robot_dog", TASK_COMPLETED, "");
  EXPECT_EQ(mission.step("t1")->state, TASK_COMPLETED);
  EXPECT_EQ(mission.goal_state("g1"), TASK_COMPLETED);
  EXPECT_TRUE(mission.all_goals_finished());
}

TEST(Mission, ReplanningCancelsStepsThatHaveNotStarted) {
  Mission mission;
  ProposedPlan plan;
  plan.goals.push_back({"new1", "two things", "sequential", "", {}});
  plan.steps.push_back(step("s1", "waffle", "go to bottle"));
  plan.steps.push_back(step("s2", "waffle", "pick bottle", {"s1"}));
  mission.apply(plan, "c1", false);
  mission.mark_dispatched("t1");
  mission.apply(single("burger", "go to home"), "e1", true);
  EXPECT_EQ(mission.step("t2")->state, TASK_CANCELLED);
  EXPECT_EQ(mission.step("t1")->state, TASK_PENDING);  // dispatched work is stopped explicitly, not here
}

TEST(Mission, FailureFailsTheGoalAndACompletedMemberCannotBeRevived) {
  Mission mission;
  mission.apply(single("waffle", "pick bottle"), "c1", false);
  mission.mark_dispatched("t1");
  ASSERT_TRUE(mission.on_status("t1", "waffle", TASK_FAILED, "pick(bottle) failed: out of reach"));
  EXPECT_EQ(mission.goal_state("g1"), TASK_FAILED);
  EXPECT_FALSE(mission.on_status("t1", "waffle", TASK_COMPLETED, ""));
  EXPECT_EQ(mission.step("t1")->detail, "pick(bottle) failed: out of reach");
}

TEST(Mission, TeamStepCompletesOnlyWhenEveryMemberDid) {
  Mission mission;
  ProposedPlan plan;
  plan.goals.push_back({"new1", "carry the box", "coordinated", "", {"s1"}});
  ProposedStep team = step("s1", "waffle", "carry box to (4,0) in formation");
  team.assignees = {"waffle", "burger1", "burger2"};
  plan.steps.push_back(team);
  mission.apply(plan, "c1", false);
  mission.mark_dispatched("t1");
  EXPECT_FALSE(mission.step("t1")->team_id.empty());
  mission.on_status("t1", "waffle", TASK_COMPLETED, "");
  mission.on_status("t1", "burger1", TASK_COMPLETED, "");
  EXPECT_NE(mission.step("t1")->state, TASK_COMPLETED);
  mission.on_status("t1", "burger2", TASK_COMPLETED, "");
  EXPECT_EQ(mission.step("t1")->state, TASK_COMPLETED);
}

TEST(Mission, HumanStepsWaitForTheHuman) {
  Mission mission;
  ProposedPlan plan;
  plan.goals.push_back({"new1", "ball into box", "sequential", "", {"s1"}});
  ProposedStep human = step("s1", "human", "put the blue ball into the box", {}, "new1", STEP_HUMAN);
  plan.steps.push_back(human);
  mission.apply(plan, "c1", false);
  ASSERT_EQ(mission.ready_steps(), std::vector<std::string>{"t1"});
  mission.mark_dispatched("t1");
  EXPECT_FALSE(mission.on_status("t1", "human", TASK_COMPLETED, "")) << "only the human's own report counts";
  EXPECT_TRUE(mission.on_human_done("t1"));
  EXPECT_EQ(mission.goal_state("g1"), TASK_COMPLETED);
  EXPECT_FALSE(mission.on_human_done("t1"));
}

TEST(Mission, InfeasibleGoalIsFinishedWithoutSteps) {
  Mission mission;
  ProposedPlan plan;
  plan.goals.push_back({"new1", "burger pick the bottle", "infeasible", "burger has no arm", {}});
  mission.apply(plan, "c1", false);
  EXPECT_EQ(mission.goal_state("g1"), TASK_FAILED);
  EXPECT_TRUE(mission.all_goals_finished());
  EXPECT_EQ(mission.goals()[0].reason, "burger has no arm");
}

TEST(Mission, SnapshotCarriesEveryGoalAndStep) {
  Mission mission;
  mission.apply(single("waffle", "go to bottle"), "c1", false);
  const Plan plan = mission.snapshot("mission", 7, "c1", "hello");
  EXPECT_EQ(plan.revision(), 7u);
  ASSERT_EQ(plan.goals().size(), 1u);
  ASSERT_EQ(plan.steps().size(), 1u);
  EXPECT_EQ(plan.goals()[0].origin(), "c1");
  EXPECT_EQ(plan.steps()[0].task(), "go to bottle");
  EXPECT_EQ(plan.steps()[0].goal(), "g1");
}


// Runs goal `robot task` to the end (dispatched, COMPLETED); returns its step id.
std::string complete_one(Mission& mission, const std::string& robot, const std::string& task, const std::string& origin) {
  const std::string id = mission.apply(single(robot, task), origin, false).front();
  mission.mark_dispatched(id);
  EXPECT_TRUE(mission.on_status(id, robot, TASK_COMPLETED, ""));
  return id;
}

TEST(Mission, FinishedGoalsBeyondTheNewestKeptLeaveTheLiveMission) {
  Mission mission;
  for (int i = 0; i < 5; ++i) complete_one(mission, "waffle", "go to p" + std::to_string(i), "c" + std::to_string(i));
  const auto retired = mission.retire_finished(2);
  EXPECT_EQ(retired.goals, (std::vector<std::string>{"g1", "g2", "g3"}));
  EXPECT_EQ(retired.steps, (std::vector<std::string>{"t1", "t2", "t3"}));
  ASSERT_EQ(mission.goals().size(), 2u);
  EXPECT_EQ(mission.goals()[0].id, "g4");
  EXPECT_EQ(mission.steps().size(), 2u);
  EXPECT_EQ(mission.retired_goals(), 3u);
  EXPECT_EQ(mission.snapshot("m", 1, "", "").retired_goals(), 3u);
  EXPECT_TRUE(mission.retire_finished(2).goals.empty()) << "nothing more to retire";
  // Ids keep counting: a new goal never reuses a retired one's id.
  EXPECT_EQ(mission.apply(single("waffle", "go home"), "c9", false).front(), "t6");
  EXPECT_EQ(mission.goals().back().id, "g6");
}

TEST(Mission, UnfinishedAndFailedGoalsAndWhatLiveStepsNeedStay) {
  Mission mission;
  complete_one(mission, "burger", "go to a", "c1");                       // g1: finished, needed below
  const std::string running = mission.apply(single("waffle", "go to b"), "c2", false).front();  // g2: running
  mission.mark_dispatched(running);
  ASSERT_TRUE(mission.on_status(running, "waffle", TASK_IN_PROGRESS, ""));
  const std::string failing = mission.apply(single("robot_dog", "walk"), "c3", false).front();  // g3: FAILED
  mission.mark_dispatched(failing);
  ASSERT_TRUE(mission.on_status(failing, "robot_dog", TASK_FAILED, "fell"));
  ProposedPlan waits;  // g4: a step that waits on g1's step
  waits.goals.push_back({"new1", "after a", "sequential", "", {"s1"}});
  waits.steps.push_back(step("s1", "burger", "go to c", {"t1"}));
  mission.apply(waits, "c4", false);
  ASSERT_EQ(mission.steps().back().depends_on, std::vector<std::string>{"t1"});
  EXPECT_TRUE(mission.retire_finished(0).goals.empty())
      << "g1 is needed by a pending step, g2 runs, g3 failed (waits for a replan), g4 is pending";
  EXPECT_EQ(mission.goals().size(), 4u);
}

TEST(Mission, AGoalWithAnUnfinishedStepStaysEvenIfItsStateLooksFinished) {
  Mission mission;
  ProposedPlan plan;
  plan.goals.push_back({"new1", "two robots", "independent", "", {"s1", "s2"}});
  plan.steps.push_back(step("s1", "waffle", "go to a"));
  plan.steps.push_back(step("s2", "burger", "stop", {}, "new1", STEP_STOP));
  const auto ids = mission.apply(plan, "c1", false);
  for (const auto& id : mission.ready_steps()) mission.mark_dispatched(id);
  ASSERT_TRUE(mission.on_status(ids[0], "waffle", TASK_COMPLETED, ""));
  EXPECT_TRUE(mission.retire_finished(0).goals.empty()) << "its stop has not been acknowledged";
  ASSERT_TRUE(mission.on_status(ids[1], "burger", TASK_COMPLETED, ""));
  EXPECT_EQ(mission.retire_finished(0).goals, std::vector<std::string>{"g1"});
  EXPECT_TRUE(mission.goals().empty());
  EXPECT_TRUE(mission.steps().empty());
}

}  // namespace
}  // namespace comuros::task_manager
