// Goals whose robot went away (agent or driver killed) and came back: each one
// is replanned when the robot is back, or ends, and is never left without steps
// and without a word. Found by `comuros soak` with only agent and driver kills
// (docs/reliability.md, "Soak": rounds 11 and 12 of seed 77).
#include <gtest/gtest.h>

#include <thread>

#include "brain_fixture.h"
#include "builtin_rounds.h"

namespace comuros::task_manager {
namespace {

RobotState unavailable(const std::string& robot) {
  RobotState state;
  state.robot(robot);
  state.type(robot);
  state.mode("offline");
  state.available(false);
  return state;
}

// Found by the multi-host rejoin test: a command for a robot whose return the
// task manager had not heard of yet was infeasible ("robot_dog is not
// available"); when the robot was back the builtin planner gave the goal a
// step that resumes it (a goal without steps counts as resumable), and the
// plan check refused it: an infeasible goal was not in the mission's
// unfinished goals, although the planning context showed it as one.
TEST_F(Fixture, TheBuiltinPlannerReplansAGoalInfeasibleWhileItsRobotWasAwayWhenTheRobotIsBack) {
  ports.model = testing::builtin;
  report_robot_states();
  brain->on_robot_gone("robot_dog");  // idle: nothing to replan
  brain->on_robot_state(unavailable("robot_dog"));
  say("c1", "robot_dog go to the bottle");
  ASSERT_EQ(ports.requests.size(), 1u) << ports.chat_dump();
  EXPECT_TRUE(ports.said("wait for robot_dog to be available again")) << ports.chat_dump();
  report_robot_states();  // robot_dog is back
  EXPECT_TRUE(ports.said("Robot robot_dog is back; replanning the failed goal(s) g1")) << ports.chat_dump();
  EXPECT_FALSE(ports.said("could not make a valid plan")) << ports.chat_dump();
  ASSERT_FALSE(ports.assigned("robot_dog").empty()) << ports.chat_dump();
  EXPECT_NE(ports.assigned("robot_dog").back().find("go to bottle"), std::string::npos) << ports.chat_dump();
}

// Round 12: robot_dog's agent was killed while it had nothing to do (so it was not
// "lost" with work), the round's carry was planned meanwhile as infeasible ("robot_dog
// is not available") and stayed FAILED after the dog was back.
TEST_F(Fixture, ACommandPlannedWhileItsIdleRobotWasAwayIsPlannedAgainWhenTheRobotIsBack) {
  brain->on_robot_gone("robot_dog");  // idle: nothing to replan, nothing said
  ports.replies.push_back(plan_json("new1", "infeasible", {}, "robot_dog is not available",
                                    "robot_dog carry the green object to (4, 0)"));
  say("c1", "robot_dog carry the green object to (4, 0)");
  ASSERT_EQ(ports.requests.size(), 1u) << ports.chat_dump();
  EXPECT_EQ(brain->mission().goal_state("g1"), TASK_FAILED);
  EXPECT_TRUE(ports.said("Goal(s) g1 wait for robot_dog to be available again")) << ports.chat_dump();
  ports.replies.push_back(plan_json("g1", "independent",
                                    {step_json("s1", "task", {"robot_dog"}, "carry green_object to (4,0)", {}, "g1")}));
  report_robot_states();  // robot_dog's agent is back
  EXPECT_TRUE(ports.said("Robot robot_dog is back; replanning the failed goal(s) g1")) << ports.chat_dump();
  ASSERT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
  EXPECT_EQ(ports.assigned("robot_dog"), std::vector<std::string>{"t1:carry green_object to (4,0)"});
  EXPECT_EQ(brain->mission().goal_state("g1"), TASK_IN_PROGRESS) << "feasible now: its steps decide";
  status("t1", "robot_dog", TASK_COMPLETED);
  EXPECT_EQ(brain->mission().goal_state("g1"), TASK_COMPLETED);
  report_robot_states();  // nothing waits any more: no further replan
  EXPECT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
}

// Every finished goal leaves the live mission at once; robot_dog goes away and its
// carry, commanded meanwhile, is found infeasible: g1 waits for it.
BrainOptions carry_waits_for_the_dog(Fixture& f) {
  BrainOptions options;
  options.live_finished_goals = 0;
  f.start(options);
  f.brain->on_robot_gone("robot_dog");
  f.ports.replies.push_back(plan_json("new1", "infeasible", {}, "robot_dog is not available",
                                      "robot_dog carry the green object to (4, 0)"));
  f.say("c1", "robot_dog carry the green object to (4, 0)");
  EXPECT_TRUE(f.ports.said("Goal(s) g1 wait for robot_dog")) << f.ports.chat_dump();
  return options;
}

// An infeasible goal that waits for its robot is not finished: finished goals
// leaving the live mission (BrainOptions::live_finished_goals) must not take it.
TEST_F(Fixture, AGoalWaitingForItsRobotStaysInTheLiveMissionWhileOthersFinish) {
  carry_waits_for_the_dog(*this);
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c2", "waffle go to the bottle");
  status("t1", "waffle", TASK_COMPLETED);  // g2 finished: it leaves the live mission, g1 stays
  ASSERT_EQ(brain->mission().goals().size(), 1u);
  EXPECT_EQ(brain->mission().goals()[0].id, "g1");
  ports.replies.push_back(plan_json("g1", "independent",
                                    {step_json("s1", "task", {"robot_dog"}, "carry green_object to (4,0)", {}, "g1")}));
  report_robot_states();  // robot_dog is back: g1 is replanned
  EXPECT_EQ(ports.assigned("robot_dog"), std::vector<std::string>{"t2:carry green_object to (4,0)"}) << ports.chat_dump();
}

// The goals waiting for a robot are journaled: a task manager restarted while robot_dog
// was away still keeps g1 in its live mission and replans it when robot_dog reports
// (before, the restarted task manager left g1 FAILED for ever).
TEST_F(Fixture, AGoalWaitingForItsRobotIsReplannedWhenTheRobotIsBackAfterARestart) {
  const BrainOptions options = carry_waits_for_the_dog(*this);
  ports.replies.push_back(plan_json("g1", "independent",
                                    {step_json("s1", "task", {"robot_dog"}, "carry green_object to (4,0)", {}, "g1")}));
  start(options);  // restarted on the same journal; robot_dog's agent reports again
  EXPECT_TRUE(ports.said("Robot robot_dog is back; replanning the failed goal(s) g1")) << ports.chat_dump();
  ASSERT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
  EXPECT_EQ(ports.assigned("robot_dog"), std::vector<std::string>{"t1:carry green_object to (4,0)"});
  // It waits no more: a finished step of another goal retires nothing of g1, and a
  // further state of robot_dog plans nothing.
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c2", "waffle go to the bottle");
  status("t2", "waffle", TASK_COMPLETED);
  EXPECT_EQ(brain->mission().goal_state("g1"), TASK_IN_PROGRESS) << ports.chat_dump();
  report_robot_states();
  EXPECT_EQ(ports.requests.size(), 3u) << ports.chat_dump();
  // And a second restart replays the same: nothing waits, g1 is dispatched, not replanned.
  start(options);
  EXPECT_EQ(ports.requests.size(), 3u) << ports.chat_dump();
  EXPECT_EQ(brain->mission().goal_state("g1"), TASK_IN_PROGRESS);
}

// A driver killed mid-step: the agent reports the step FAILED, then goes quiet. The
// failure's replan (after its settle time) finds the goal infeasible with the robot away;
// the robot had no unfinished step when it was lost, so it was never "back" either.
TEST_F(Fixture, ARobotLostJustAfterItsStepFailedHasItsGoalReplannedWhenBack) {
  BrainOptions options;
  options.failure_settle = std::chrono::milliseconds(30);
  start(options);
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "waffle go to the bottle");
  status("t1", "waffle", TASK_IN_PROGRESS);
  status("t1", "waffle", TASK_FAILED, "failed: the driver of waffle went away during go_to");
  brain->on_robot_state(unavailable("waffle"));
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  ports.replies.push_back(plan_json("g1", "infeasible", {}, "waffle is not available", "waffle go to the bottle"));
  brain->on_tick();  // the failure's replan, without waffle
  ASSERT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
  EXPECT_EQ(brain->mission().goal_state("g1"), TASK_PENDING);
  ports.replies.push_back(plan_json("g1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "g1")}));
  report_robot_states();  // the driver is back: waffle is available again
  EXPECT_TRUE(ports.said("Robot waffle is back")) << ports.chat_dump();
  ASSERT_EQ(ports.requests.size(), 3u) << ports.chat_dump();
  EXPECT_EQ(ports.assigned("waffle").back(), "t2:go to bottle") << ports.chat_dump();
}

// Round 11 (second half): the goal's robot was back, and the replan found nothing left
// to do (the work had been done meanwhile: "already satisfied"). The goal had no steps
// and stayed PENDING for ever.
TEST_F(Fixture, AGoalThatAReplanFindsAlreadyDoneIsCompleted) {
  ports.replies.push_back(plan_json("new1", "independent",
                                    {step_json("s1", "task", {"robot_dog"}, "carry green_object to (4,0)", {}, "new1")}));
  say("c1", "robot_dog carry the green object to (4, 0)");
  status("t1", "robot_dog", TASK_IN_PROGRESS);
  ports.replies.push_back(plan_json("g1", "infeasible", {}, "robot_dog is not available",
                                    "robot_dog carry the green object to (4, 0)"));
  brain->on_robot_gone("robot_dog");
  ASSERT_EQ(brain->mission().goal_state("g1"), TASK_PENDING) << ports.chat_dump();
  ports.replies.push_back(plan_json("g1", "independent", {}, "already satisfied", "robot_dog carry the green object to (4, 0)"));
  report_robot_states();
  ASSERT_EQ(ports.requests.size(), 3u) << ports.chat_dump();
  EXPECT_EQ(brain->mission().goal_state("g1"), TASK_COMPLETED) << ports.chat_dump();
  EXPECT_TRUE(ports.said("Done already: g1 the goal (already satisfied)")) << ports.chat_dump();
  ASSERT_FALSE(ports.plans.empty());
  EXPECT_EQ(ports.plans.back().goals().at(0).state(), TASK_COMPLETED);
}

// A goal whose first step was done before its robot was lost: the replan without the robot
// found it infeasible and replaced the failed step; the completed step alone made the goal
// COMPLETED (the soak's round 1, whose steps were interrupted by the fall, showed INTERRUPTED),
// and robot_back, looking for goals without steps, never replanned it.
TEST_F(Fixture, AGoalWithDoneStepsFoundInfeasibleWhileItsRobotIsLostWaitsAndIsReplannedWhenBack) {
  ports.replies.push_back(plan_json("new1", "sequential",
                                    {step_json("s1", "task", {"robot_dog"}, "go to (1,0)", {}, "new1"),
                                     step_json("s2", "task", {"robot_dog"}, "carry green_object to (4,0)", {"s1"}, "new1")}));
  say("c1", "robot_dog go to (1, 0), then carry the green object to (4, 0)");
  status("t1", "robot_dog", TASK_COMPLETED);
  status("t2", "robot_dog", TASK_IN_PROGRESS);
  ports.replies.push_back(plan_json("g1", "infeasible", {}, "robot_dog is not available",
                                    "robot_dog go to (1, 0), then carry the green object to (4, 0)"));
  brain->on_robot_gone("robot_dog");
  ASSERT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
  EXPECT_EQ(brain->mission().goal_state("g1"), TASK_PENDING) << "not done: its last step never ran";
  EXPECT_TRUE(ports.said("Goal(s) g1 wait for robot_dog")) << ports.chat_dump();
  ports.replies.push_back(plan_json("g1", "sequential", {step_json("s1", "task", {"robot_dog"}, "carry green_object to (4,0)", {}, "g1")}));
  report_robot_states();
  ASSERT_EQ(ports.requests.size(), 3u) << ports.chat_dump();
  EXPECT_EQ(ports.assigned("robot_dog").back(), "t3:carry green_object to (4,0)");
  status("t3", "robot_dog", TASK_COMPLETED);
  EXPECT_EQ(brain->mission().goal_state("g1"), TASK_COMPLETED);
}

// The same for a new command: a goal planned without steps because it holds already.
TEST_F(Fixture, ACommandThatHoldsAlreadyIsCompletedAtOnce) {
  ports.replies.push_back(plan_json("new1", "independent", {}, "already satisfied", "waffle go to (0, 1.2)"));
  say("c1", "waffle go to (0, 1.2)");
  ASSERT_EQ(ports.requests.size(), 1u) << ports.chat_dump();
  EXPECT_EQ(brain->mission().goal_state("g1"), TASK_COMPLETED);
  EXPECT_TRUE(ports.assignments.empty());
}

// robot_dog's carry runs; its driver goes (the agent reports "driver_gone"); the
// replan without the dog gives the carry to a human (t2). Returns the dog's state.
RobotState dogs_carry_goes_to_a_human(Fixture& f) {
  f.ports.replies.push_back(plan_json("new1", "independent",
                                      {step_json("s1", "task", {"robot_dog"}, "carry green_object to (4,0)", {}, "new1")}));
  f.say("c1", "robot_dog carry the green object to (4, 0)");
  f.status("t1", "robot_dog", TASK_IN_PROGRESS);
  f.ports.replies.push_back(plan_json("g1", "independent",
                                      {step_json("s1", "human", {"human"}, "carry green_object to (4,0)", {}, "g1")}));
  RobotState gone = unavailable("robot_dog");
  gone.mode("driver_gone");
  f.brain->on_robot_state(gone);
  return gone;
}

// A robot lost mid-step (its agent said "driver_gone" before its step failed): the
// replan without it gives the work to a human. The robot is back before the human
// reports done: the work goes back to the robots, and the human is told it is no
// longer needed (found by the crash test of a formation follower's driver, where the
// mission then waited for a person for ever).
TEST_F(Fixture, WorkHandedToAHumanWhileItsRobotWasAwayGoesBackToTheRobotsWhenItReturns) {
  const BrainOptions options;
  const RobotState gone = dogs_carry_goes_to_a_human(*this);
  ASSERT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
  EXPECT_TRUE(ports.said("Human help needed (t2)")) << ports.chat_dump();
  EXPECT_TRUE(ports.said("Goal(s) g1 went to a human while robot_dog is away")) << ports.chat_dump();
  // The agent's late FAILED changes nothing: the step was failed when the robot was lost.
  status("t1", "robot_dog", TASK_FAILED, "failed: the driver of robot_dog went away during carry_to");
  EXPECT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
  brain->on_robot_state(gone);  // still away (re-sent every deadline period): nothing new
  EXPECT_EQ(ports.requests.size(), 2u) << ports.chat_dump();

  ports.replies.push_back(plan_json("g1", "independent",
                                    {step_json("s1", "task", {"robot_dog"}, "carry green_object to (4,0)", {}, "g1")}));
  report_robot_states();  // the driver is back
  EXPECT_TRUE(ports.said("Robot robot_dog is back; replanning goal(s) g1, given to a human while it was away: "
                         "human step(s) t2 no longer needed"))
      << ports.chat_dump();
  ASSERT_EQ(ports.requests.size(), 3u) << ports.chat_dump();
  EXPECT_EQ(ports.assigned("robot_dog").back(), "t3:carry green_object to (4,0)") << ports.chat_dump();
  EXPECT_NE(brain->mission().step("t2")->detail.find("no longer needed: robot robot_dog is back"), std::string::npos)
      << brain->mission().step("t2")->detail;
  EXPECT_EQ(brain->mission().goal_state("g1"), TASK_IN_PROGRESS);
  report_robot_states();  // taken back once: a further state plans nothing
  EXPECT_EQ(ports.requests.size(), 3u) << ports.chat_dump();
  // The human's late "done" is refused, politely; the robot finishes the goal.
  UserCommand done;
  done.id("c2");
  done.kind(COMMAND_HUMAN_DONE);
  done.ref("t2");
  brain->on_command(done);
  EXPECT_TRUE(ports.said("There is no open human step 't2'")) << ports.chat_dump();
  status("t3", "robot_dog", TASK_COMPLETED);
  EXPECT_EQ(brain->mission().goal_state("g1"), TASK_COMPLETED) << ports.chat_dump();

  // Replayed from the journal, the restarted task manager has the same mission.
  start(options);
  EXPECT_EQ(ports.requests.size(), 3u) << ports.chat_dump();
  EXPECT_EQ(brain->mission().goal_state("g1"), TASK_COMPLETED);
}

// Done by the human before the robot is back: nothing is taken back.
TEST_F(Fixture, WorkAHumanReportedDoneIsNotTakenBackWhenTheRobotReturns) {
  dogs_carry_goes_to_a_human(*this);
  UserCommand done;
  done.id("c2");
  done.kind(COMMAND_HUMAN_DONE);
  done.ref("t2");
  brain->on_command(done);
  EXPECT_EQ(brain->mission().goal_state("g1"), TASK_COMPLETED) << ports.chat_dump();
  report_robot_states();
  EXPECT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
  EXPECT_FALSE(ports.said("no longer needed")) << ports.chat_dump();
}

}  // namespace
}  // namespace comuros::task_manager
