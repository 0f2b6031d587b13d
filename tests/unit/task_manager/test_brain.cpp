// The task manager's decisions with scripted model replies: each class of
// goal, dispatch rules, each replanning rule, retries, and recovery from the
// journal after a crash.
#include <gtest/gtest.h>

#include <thread>

#include <unistd.h>

#include <deque>

#include "brain_fixture.h"
#include "comuros/clock.h"
#include "comuros/task_manager/records.h"

namespace comuros::task_manager {
namespace {

TEST_F(Fixture, IndependentGoalIsDispatchedWithADeterministicAssignmentId) {
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "waffle go to the bottle");
  ASSERT_EQ(ports.assignments.size(), 1u) << ports.chat_dump();
  EXPECT_EQ(ports.assignments[0].assignment_id(), brain->mission_id() + "/t1");
  EXPECT_EQ(ports.assignments[0].text(), "go to bottle");
  EXPECT_TRUE(ports.said("Plan (independent)")) << ports.chat_dump();
  EXPECT_DOUBLE_EQ(ports.requests[0].temperature(), 0.5);
  EXPECT_FALSE(ports.plans.empty());
  say("c1", "waffle go to the bottle");  // a repeat of an accepted command
  EXPECT_EQ(ports.requests.size(), 1u);
}

TEST_F(Fixture, SequentialStepsWaitForTheirDependencyNotForOtherRobots) {
  ports.replies.push_back(plan_json("new1", "sequential",
                                    {step_json("s1", "task", {"robot_dog"}, "sit", {}, "new1"),
                                     step_json("s2", "task", {"waffle"}, "go to robot_dog", {"s1"}, "new1")}));
  say("c1", "load the dog");
  ASSERT_EQ(ports.assigned("waffle").size(), 0u);
  ASSERT_EQ(ports.assigned("robot_dog").size(), 1u);
  status("t1", "burger", TASK_COMPLETED);  // not an assignee: never advances the plan
  EXPECT_EQ(ports.assigned("waffle").size(), 0u);
  status("t1", "robot_dog", TASK_COMPLETED);
  EXPECT_EQ(ports.assigned("waffle"), std::vector<std::string>{"t2:go to robot_dog"});
}

TEST_F(Fixture, CoordinatedStepGoesToEveryMemberWithOneTeamId) {
  ports.replies.push_back(plan_json("new1", "coordinated", {step_json("s1", "task", {"waffle", "burger"}, "push the box together", {}, "new1")}));
  say("c1", "push the box together");
  ASSERT_EQ(ports.assignments.size(), 2u) << ports.chat_dump();
  EXPECT_EQ(ports.assignments[0].team_id(), ports.assignments[1].team_id());
  EXPECT_FALSE(ports.assignments[0].team_id().empty());
  EXPECT_TRUE(ports.said("cannot be checked")) << "team steps are not in the symbolic model" << ports.chat_dump();
  status("t1", "waffle", TASK_COMPLETED);
  EXPECT_EQ(brain->mission().step("t1")->state, TASK_PENDING) << "a team step is done when all members are";
  status("t1", "burger", TASK_COMPLETED);
  EXPECT_EQ(brain->mission().step("t1")->state, TASK_COMPLETED);
}

// One member's failure fails the team step; the members still running it are stopped
// (not left running a broken team's motion ahead of the replan's steps), and their own
// failures that follow are the same failure: one replan, counted once.
TEST_F(Fixture, ATeamStepFailedByOneMemberStopsTheOthersAndIsReplannedOnce) {
  BrainOptions options;
  options.failure_settle = std::chrono::milliseconds(0);
  start(options);
  ports.replies.push_back(plan_json("new1", "coordinated",
                                    {step_json("s1", "task", {"waffle", "burger", "robot_dog"}, "push the box together", {}, "new1")}));
  say("c1", "push the box together");
  for (const char* robot : {"waffle", "burger", "robot_dog"}) status("t1", robot, TASK_IN_PROGRESS);
  ports.replies.push_back(plan_json("g1", "coordinated",
                                    {step_json("s1", "task", {"waffle", "burger", "robot_dog"}, "push the box together", {}, "g1")}));
  status("t1", "burger", TASK_FAILED, "the box slipped");
  ASSERT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
  for (const char* robot : {"waffle", "robot_dog"}) {
    const auto sent = ports.assigned(robot);
    ASSERT_EQ(sent.size(), 3u) << robot << "\n" << ports.chat_dump();
    EXPECT_EQ(sent[1], "t1/stop:stop: burger failed") << robot;  // before the replanned step
    EXPECT_EQ(sent[2], "t2:push the box together") << robot;
  }
  EXPECT_EQ(ports.assigned("burger").back(), "t2:push the box together");
  status("t1", "waffle", TASK_FAILED, "the team broke up");
  status("t1", "robot_dog", TASK_INTERRUPTED, "stopped by task manager");
  EXPECT_EQ(ports.requests.size(), 2u) << "one failure, one replan\n" << ports.chat_dump();
  EXPECT_FALSE(ports.said("t1 (waffle: push the box together) failed")) << ports.chat_dump();
}

TEST_F(Fixture, HumanStepWaitsInTheChatForHumanDone) {
  ports.replies.push_back(plan_json("new1", "sequential",
                                    {step_json("s1", "human", {"human"}, "put the ball in the box", {}, "new1"),
                                     step_json("s2", "task", {"waffle"}, "go to bottle", {"s1"}, "new1")}));
  say("c1", "ball in the box, then waffle to the bottle");
  EXPECT_TRUE(ports.said("Human help needed (t1): put the ball in the box")) << ports.chat_dump();
  EXPECT_TRUE(ports.assignments.empty());
  UserCommand done;
  done.id("c2");
  done.kind(COMMAND_HUMAN_DONE);
  done.ref("t1");
  brain->on_command(done);
  EXPECT_EQ(ports.assigned("waffle"), std::vector<std::string>{"t2:go to bottle"});
}

TEST_F(Fixture, InfeasibleGoalTellsTheUserWhy) {
  ports.replies.push_back(plan_json("new1", "infeasible", {}, "no robot can fly", "fly to the moon"));
  say("c1", "fly to the moon");
  EXPECT_TRUE(ports.assignments.empty());
  EXPECT_TRUE(ports.said("Infeasible: fly to the moon (no robot can fly)")) << ports.chat_dump();
}

TEST_F(Fixture, RejectedPlanGoesBackOnceWithTheExactProblems) {
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"Waffle"}, "go to bottle", {}, "new1")}));
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "waffle go to the bottle");
  ASSERT_EQ(ports.requests.size(), 2u);
  EXPECT_NE(ports.requests[1].messages_json().find("'Waffle' is not a robot of this scenario"), std::string::npos);
  EXPECT_EQ(ports.assignments.size(), 1u);
}

TEST_F(Fixture, PlanStillInvalidAfterTheRetryIsExplained) {
  for (int i = 0; i < 2; ++i) {
    ports.replies.push_back(plan_json("new1", "sequential", {step_json("s1", "task", {"waffle"}, "place green_object on robot_dog", {}, "new1")}));
  }
  say("c1", "load the dog");
  EXPECT_EQ(ports.requests.size(), 2u);
  EXPECT_TRUE(ports.assignments.empty());
  EXPECT_TRUE(ports.said("I could not make a valid plan")) << ports.chat_dump();
  EXPECT_TRUE(ports.said("waffle is not holding green_object")) << ports.chat_dump();
}

TEST_F(Fixture, FailedGatewayReplyIsAskedOnceMoreWithTheError) {
  LlmReply cut;
  cut.ok(false);
  cut.error("every model of route 'planner' failed: openai:m@http://h/v1: the reply was cut off at max_tokens=2048");
  ports.full_replies.push_back(cut);
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "waffle go to the bottle");
  ASSERT_EQ(ports.requests.size(), 2u);
  EXPECT_NE(ports.requests[1].messages_json().find("your previous answer could not be used"), std::string::npos);
  EXPECT_NE(ports.requests[1].messages_json().find("cut off at max_tokens=2048"), std::string::npos);
  EXPECT_EQ(ports.assignments.size(), 1u);
  EXPECT_TRUE(ports.said("The planner model had trouble before this plan: the first request failed")) << ports.chat_dump();
}

TEST_F(Fixture, GatewayFailingTwiceTellsTheUserWhyAndAsksForHelp) {
  LlmReply down;
  down.ok(false);
  down.error("every model of route 'planner' failed: openai:a@http://a/v1: HTTP 503; openai:b@http://b/v1: connection dropped");
  ports.full_replies.push_back(down);
  ports.full_replies.push_back(down);
  say("c1", "waffle go to the bottle");
  EXPECT_EQ(ports.requests.size(), 2u);
  EXPECT_TRUE(ports.assignments.empty());
  ASSERT_FALSE(ports.chats.empty());
  const std::string last = ports.chats.back().text();
  EXPECT_TRUE(is_planning_failure(last)) << last;
  EXPECT_EQ(ports.chats.back().ref(), "c1");
  EXPECT_NE(last.find("\"waffle go to the bottle\" (asked the model 2 times)"), std::string::npos) << last;
  EXPECT_NE(last.find("openai:a@http://a/v1: HTTP 503; openai:b@http://b/v1: connection dropped"), std::string::npos) << last;
  EXPECT_NE(last.find("I need help"), std::string::npos) << last;
}

TEST_F(Fixture, PlanFromAFallbackModelIsAnnounced) {
  LlmReply fallback;
  fallback.ok(true);
  fallback.content(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  fallback.attempts_json(json::array({{{"model", "openai:a@http://a/v1"}, {"ok", false}, {"error", "timed out"}},
                                      {{"model", "openai:b@http://b/v1"}, {"ok", true}, {"retried", json::array()}}})
                             .dump());
  ports.full_replies.push_back(fallback);
  say("c1", "waffle go to the bottle");
  EXPECT_EQ(ports.assignments.size(), 1u);
  EXPECT_TRUE(ports.said("The planner model had trouble before this plan: openai:a@http://a/v1 failed (timed out); "
                         "answered by openai:b@http://b/v1."))
      << ports.chat_dump();
}

TEST_F(Fixture, IrrelevantEventChangesNothingAndSaysSo) {
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "waffle go to the bottle");
  ClassifiedEvent event;
  event.id("e1");
  event.source("burger");
  event.text("it stopped raining");
  event.relevant(false);
  event.reason("no active task concerns the weather");
  brain->on_event(event);
  EXPECT_EQ(ports.requests.size(), 1u);
  EXPECT_TRUE(ports.said("is not relevant to the active tasks (no active task concerns the weather); nothing changes"))
      << ports.chat_dump();
}

TEST_F(Fixture, RelevantEventReplansOnlyUnfinishedWork) {
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "waffle go to the bottle");
  status("t1", "waffle", TASK_IN_PROGRESS);
  ports.replies.push_back(R"({"goals": [], "steps": [)" + step_json("s1", "stop", {"waffle"}, "", {}, "") + "," +
                          step_json("s2", "task", {"waffle"}, "resume go to bottle", {"s1"}, "g1", "g1") +
                          R"(], "message": "replanned"})");
  ClassifiedEvent event;
  event.id("e1");
  event.source("burger");
  event.text("the bottle moved");
  event.relevant(true);
  brain->on_event(event);
  ASSERT_EQ(ports.requests.size(), 2u);
  const json context = json::parse(ports.requests[1].context_json());
  EXPECT_EQ(context["events"][0]["text"], "the bottle moved");
  EXPECT_EQ(ports.assigned("waffle"), (std::vector<std::string>{"t1:go to bottle", "t2:stop"}))
      << "the stop goes first; the resume waits for it";
  status("t1", "waffle", TASK_INTERRUPTED, "stopped by task manager");
  status("t2", "waffle", TASK_COMPLETED);
  EXPECT_EQ(ports.assigned("waffle").back(), "t3:resume go to bottle");
}

TEST_F(Fixture, FailedStepTriggersAReplanOnceItsSettleTimeIsOver) {
  BrainOptions options;
  options.failure_settle = std::chrono::milliseconds(30);
  start(options);
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "waffle go to the bottle");
  ports.replies.push_back(plan_json("g1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "g1")}));
  status("t1", "waffle", TASK_FAILED, "go_to(bottle) failed: blocked");
  brain->on_tick();
  EXPECT_EQ(ports.requests.size(), 1u) << "the replan waits for what the robot may report with it";
  // Meanwhile the goal is published as still in progress: its replan is pending, it has not failed.
  ASSERT_FALSE(ports.plans.empty());
  ASSERT_EQ(ports.plans.back().goals().size(), 1u);
  EXPECT_EQ(ports.plans.back().goals()[0].state(), TASK_IN_PROGRESS);
  EXPECT_EQ(ports.plans.back().goals()[0].reason(), "step t1 failed; replanning");
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  brain->on_tick();
  ASSERT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
  EXPECT_NE(ports.requests[1].context_json().find("go_to(bottle) failed: blocked"), std::string::npos);
  EXPECT_EQ(ports.assigned("waffle").back(), "t2:go to bottle");
  EXPECT_EQ(brain->mission().step("t1")->state, TASK_CANCELLED) << "the failed attempt is replaced";
}

TEST_F(Fixture, AFailureAndTheRobotsEventAreReplannedTogetherOnce) {
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "waffle go to the bottle");
  status("t1", "waffle", TASK_FAILED, "pick(bottle) failed: it slipped");
  ports.replies.push_back(plan_json("g1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "g1")}));
  ClassifiedEvent event;
  event.id("e1");
  event.source("waffle");
  event.text("bottle fell on the floor");
  event.relevant(true);
  brain->on_event(event);
  ASSERT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
  const json context = json::parse(ports.requests[1].context_json());
  ASSERT_EQ(context["events"].size(), 2u) << context["events"].dump();
  EXPECT_EQ(context["events"][0]["text"], "bottle fell on the floor");
  EXPECT_NE(context["events"][1]["text"].get<std::string>().find("it slipped"), std::string::npos);
  brain->on_tick();
  EXPECT_EQ(ports.requests.size(), 2u) << "the failure was handled with the event";
}

TEST_F(Fixture, LostRobotTriggersAReplanWithoutIt) {
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "go to the bottle");
  ports.replies.push_back(plan_json("g1", "independent", {step_json("s1", "task", {"burger"}, "go to bottle", {}, "g1")}));
  brain->on_robot_gone("waffle");
  ASSERT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
  const json context = json::parse(ports.requests[1].context_json());
  for (const auto& robot : context["robots"]) {
    if (robot["name"] == "waffle") {
      EXPECT_FALSE(robot["state"]["available"].get<bool>());
    }
  }
  EXPECT_TRUE(ports.said("Robot waffle is lost")) << ports.chat_dump();
  EXPECT_EQ(ports.assigned("burger"), std::vector<std::string>{"t2:go to bottle"});
  brain->on_robot_gone("waffle");  // reported again: nothing new
  EXPECT_EQ(ports.requests.size(), 2u);
}

// Found by `comuros soak` (docs/reliability.md, "Soak"): the failure replan after a driver went
// away found the goal infeasible ("waffle is not available"); the goal was left without steps,
// PENDING, and was never planned again when waffle came back (only FAILED goals were).
TEST_F(Fixture, AGoalReplannedAsInfeasibleWhileItsRobotWasLostIsPlannedAgainWhenTheRobotIsBack) {
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "waffle go to the bottle");
  status("t1", "waffle", TASK_IN_PROGRESS);
  ports.replies.push_back(plan_json("g1", "infeasible", {}, "waffle is not available", "waffle go to the bottle"));
  brain->on_robot_gone("waffle");
  ASSERT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
  ASSERT_NE(brain->mission().goal_state("g1"), TASK_COMPLETED);
  ports.replies.push_back(plan_json("g1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "g1")}));
  report_robot_states();  // waffle is available again
  EXPECT_TRUE(ports.said("Robot waffle is back")) << ports.chat_dump();
  ASSERT_EQ(ports.requests.size(), 3u) << ports.chat_dump();
  ASSERT_FALSE(ports.assigned("waffle").empty());
  EXPECT_EQ(ports.assigned("waffle").back(), "t2:go to bottle") << ports.chat_dump();
}

// Found by `comuros bench scale --robots 100`: a probe planned while some
// robots' states were late was replanned (for the whole team) whenever any
// robot came back, 88 times during one start.
TEST_F(Fixture, AGoalInfeasibleWhileARobotWasAwayIsReplannedOnlyWhenThatRobotIsBack) {
  brain->on_robot_gone("waffle");  // it had no work: nothing to replan
  ASSERT_EQ(ports.requests.size(), 0u) << ports.chat_dump();
  ports.replies.push_back(plan_json("new1", "infeasible", {}, "waffle is not available", "waffle go to the bottle"));
  say("c1", "waffle go to the bottle");
  ASSERT_EQ(ports.requests.size(), 1u) << ports.chat_dump();
  brain->on_robot_gone("robot_dog");
  report_robot_state("robot_dog");  // back, but the goal never waited for it
  EXPECT_EQ(ports.requests.size(), 1u) << ports.chat_dump();
  ports.replies.push_back(plan_json("g1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "g1")}));
  report_robot_state("waffle");
  EXPECT_TRUE(ports.said("Robot waffle is back")) << ports.chat_dump();
  ASSERT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
  ASSERT_FALSE(ports.assigned("waffle").empty()) << ports.chat_dump();
}

TEST_F(Fixture, RestartRebuildsTheMissionAndResendsUnfinishedWorkWithTheSameIds) {
  ports.replies.push_back(plan_json("new1", "sequential",
                                    {step_json("s1", "task", {"robot_dog"}, "sit", {}, "new1"),
                                     step_json("s2", "task", {"waffle"}, "go to robot_dog", {"s1"}, "new1")}));
  say("c1", "load the dog");
  status("t1", "robot_dog", TASK_IN_PROGRESS);
  const std::string mission = brain->mission_id();
  const auto first_id = ports.assignments.at(0).assignment_id();
  ports.assignments.clear();
  start();  // as after kill -9: a new brain on the same journal
  EXPECT_EQ(brain->mission_id(), mission);
  EXPECT_EQ(ports.requests.size(), 1u) << "nothing is planned twice";
  ASSERT_EQ(ports.assignments.size(), 1u);
  EXPECT_EQ(ports.assignments[0].assignment_id(), first_id) << "re-sent with the same id (agents ignore repeats)";
  EXPECT_TRUE(ports.said("recovered the mission from my journal")) << ports.chat_dump();
  say("c1", "load the dog");  // the command is still known as accepted
  EXPECT_EQ(ports.requests.size(), 1u);
  status("t1", "robot_dog", TASK_COMPLETED);
  EXPECT_EQ(ports.assigned("waffle"), std::vector<std::string>{"t2:go to robot_dog"});
}

// The ids remembered for dropping repeats are bounded (BrainOptions::remembered_inputs),
// yet a restart on a journal with many more inputs than that handles none of them again:
// what is pending is what was accepted and not handled, not what is not remembered.
TEST_F(Fixture, MoreInputsThanRememberedAreNotHandledAgainAfterARestartAndRecentRepeatsAreDropped) {
  BrainOptions options;
  options.remembered_inputs = 3;
  start(options);
  for (int i = 1; i <= 6; ++i) {
    ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
    say("c" + std::to_string(i), "waffle go to the bottle");
    status("t" + std::to_string(i), "waffle", TASK_COMPLETED);
  }
  ASSERT_EQ(ports.requests.size(), 6u) << ports.chat_dump();
  start(options);  // replays six commands, remembers the last three
  EXPECT_EQ(ports.requests.size(), 6u) << "nothing is planned again\n" << ports.chat_dump();
  say("c6", "waffle go to the bottle");  // a repeat within what DDS re-delivers
  say("c4", "waffle go to the bottle");
  EXPECT_EQ(ports.requests.size(), 6u) << ports.chat_dump();
}

TEST_F(Fixture, CommandAcceptedButNotPlannedBeforeACrashIsPlannedAfterRestart) {
  UserCommand command;
  command.id("c9");
  command.kind(COMMAND_SAY);
  command.text("waffle go to the bottle");
  auto record = command_record(command);
  ASSERT_TRUE(journal->append(record));  // accepted; the process died before planning
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  start();
  EXPECT_EQ(ports.requests.size(), 1u);
  EXPECT_EQ(ports.assigned("waffle").size(), 1u) << ports.chat_dump();
}

TEST_F(Fixture, CommandBeforeTheRobotsReportedIsHeldUntilTheyHave) {
  brain = std::make_unique<Brain>(testing::hardware(), BrainOptions{}, *journal, ports);  // fresh, nothing reported
  brain->recover();
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "waffle go to the bottle");
  say("c2", "");  // held behind c1, in order
  EXPECT_TRUE(ports.requests.empty());
  EXPECT_TRUE(ports.said("to report a state before planning")) << ports.chat_dump();
  brain->on_tick();
  EXPECT_TRUE(ports.requests.empty());
  report_robot_states();
  ASSERT_EQ(ports.requests.size(), 1u) << ports.chat_dump();
  ASSERT_EQ(ports.assignments.size(), 1u) << ports.chat_dump();
  EXPECT_EQ(ports.assignments[0].robot(), "waffle");
  EXPECT_TRUE(ports.said("I received an empty command")) << ports.chat_dump();
}

TEST_F(Fixture, TheWaitForRobotStatesIsBounded) {
  BrainOptions options;
  options.robot_discovery = std::chrono::milliseconds(0);
  brain = std::make_unique<Brain>(testing::hardware(), options, *journal, ports);
  brain->recover();
  ports.replies.push_back(plan_json("new1", "infeasible", {}, "waffle is not available"));
  say("c1", "waffle go to the bottle");
  ASSERT_EQ(ports.requests.size(), 1u) << ports.chat_dump();  // planned at once with what it knows
  EXPECT_FALSE(ports.said("to report a state before planning")) << ports.chat_dump();
}

TEST_F(Fixture, AnUnacknowledgedAssignmentIsSentAgainUntilTheRobotReports) {
  BrainOptions options;
  options.resend_after = std::chrono::milliseconds(0);
  brain = std::make_unique<Brain>(testing::hardware(), options, *journal, ports);
  brain->recover();
  report_robot_states();
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "waffle go to the bottle");
  ASSERT_EQ(ports.assignments.size(), 1u) << ports.chat_dump();
  brain->on_tick();
  ASSERT_EQ(ports.assignments.size(), 2u);
  EXPECT_EQ(ports.assignments[1].assignment_id(), ports.assignments[0].assignment_id());
  status("t1", "waffle", TASK_IN_PROGRESS);
  const size_t sent = ports.assignments.size();
  brain->on_tick();
  EXPECT_EQ(ports.assignments.size(), sent);  // acknowledged: not sent again
}

// Waffle's n-th progress line in the chat, id "robot-n".
ChatMessage robot_progress(int n) {
  ChatMessage m;
  m.id("robot-" + std::to_string(n));
  m.role(CHAT_ROBOT);
  m.source("waffle");
  m.text("progress " + std::to_string(n));
  return m;
}

TEST_F(Fixture, TheChatIsJournaledAndServedInOrderAfterARestart) {
  for (int n = 1; n <= 5; ++n) {
    brain->on_chat(robot_progress(n));
    brain->on_chat(robot_progress(n));  // the same message again (DDS history on reconnect): logged once
  }
  ASSERT_EQ(brain->chat_page(0, 100).messages.size(), 5u);
  start();  // restart on the same journal
  ChatPage first = brain->chat_page(0, 2);
  ASSERT_EQ(first.messages.size(), 2u);
  EXPECT_EQ(first.messages[0].id(), "robot-1");
  EXPECT_TRUE(first.more);
  ChatPage rest = brain->chat_page(first.last, 100);
  ASSERT_EQ(rest.messages.size(), 3u);
  EXPECT_EQ(rest.messages[2].text(), "progress 5");
  EXPECT_FALSE(rest.more);
  // The recovered chat feeds the planning prompt's history too.
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "waffle go to the bottle");
  ASSERT_EQ(ports.requests.size(), 1u);
  EXPECT_NE(ports.requests[0].context_json().find("progress 5"), std::string::npos);
}

TEST_F(Fixture, TheChatKeptInMemoryIsBoundedAlsoAfterARestart) {
  BrainOptions options;
  options.chat_kept = 3;
  start(options);
  for (int n = 1; n <= 7; ++n) brain->on_chat(robot_progress(n));
  for (int restart = 0; restart < 2; ++restart) {
    const ChatPage page = brain->chat_page(0, 100);
    ASSERT_EQ(page.messages.size(), 3u);
    EXPECT_EQ(page.messages[0].id(), "robot-5") << "the newest are kept";
    EXPECT_EQ(page.last, 7u) << "positions do not change";
    start(options);  // the journal keeps all 7; the restarted task manager keeps 3 again
  }
}

TEST_F(Fixture, TextProfileReadsTheOriginalFormat) {
  BrainOptions options;
  options.profile = Profile::kComurosText;
  brain = std::make_unique<Brain>(testing::hardware(), options, *journal, ports);
  brain->recover();
  for (const auto& spec : testing::hardware().robots) {
    RobotState state;
    state.robot(spec.name);
    Pose2D pose;
      pose.x(spec.start[0]);
      pose.y(spec.start[1]);
      pose.theta(spec.start[2]);
      state.pose(pose);
    state.available(true);
    brain->on_robot_state(state);
  }
  ports.replies.push_back("Independent Tasks:\nWaffle tasks: go to the bottle\nmultirobot_list: []\nsinglerobot_list: ['Waffle']");
  say("c1", "waffle go to the bottle");
  ASSERT_EQ(ports.assignments.size(), 1u) << ports.chat_dump();
  EXPECT_EQ(ports.assignments[0].robot(), "waffle");
  EXPECT_EQ(ports.requests[0].schema_json(), "");
  EXPECT_NE(ports.requests[0].messages_json().find("Independent Tasks:"), std::string::npos);
}

}  // namespace
}  // namespace comuros::task_manager

namespace comuros::task_manager {
namespace {

RobotState waffle_at(double x) {
  RobotState state;
  state.robot("waffle");
  state.type("waffle");
  Pose2D pose;
  pose.x(x);
  state.pose(pose);
  state.mode("busy");
  state.available(true);
  return state;
}

std::string last_detail(const ScriptedPorts& ports, const std::string& step) {
  for (const PlanStep& s : ports.plans.back().steps())
    if (s.id() == step) return s.detail();
  return "";
}

TEST_F(Fixture, WatchdogFlagsAStepWithoutProgressAndClearsItWhenTheRobotMoves) {
  BrainOptions options;
  options.watchdog = std::chrono::milliseconds(60);
  start(options);
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "waffle go to the bottle");
  status("t1", "waffle", TASK_IN_PROGRESS);
  brain->on_tick();
  brain->on_robot_state(waffle_at(0.5));  // moving: progress
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  brain->on_tick();
  EXPECT_FALSE(ports.said("Watchdog")) << ports.chat_dump();
  std::this_thread::sleep_for(std::chrono::milliseconds(120));
  brain->on_robot_state(waffle_at(0.5));  // the same state again: no progress
  brain->on_tick();
  ASSERT_TRUE(ports.said("Watchdog: step t1 (waffle: go to bottle) has shown no progress")) << ports.chat_dump();
  EXPECT_TRUE(ports.said("tell me how to proceed")) << ports.chat_dump();
  EXPECT_NE(last_detail(ports, "t1").find("stalled: no progress"), std::string::npos) << last_detail(ports, "t1");
  const auto said_before = ports.chats.size();
  brain->on_tick();
  EXPECT_EQ(ports.chats.size(), said_before) << "flagged once, not on every tick";
  brain->on_robot_state(waffle_at(0.8));
  brain->on_tick();
  EXPECT_TRUE(ports.said("Step t1 (waffle) is making progress again")) << ports.chat_dump();
  EXPECT_EQ(last_detail(ports, "t1").find("stalled"), std::string::npos) << last_detail(ports, "t1");
}

TEST_F(Fixture, WatchdogIgnoresFinishedStepsAndCanBeTurnedOff) {
  BrainOptions options;
  options.watchdog = std::chrono::milliseconds(0);
  start(options);
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "waffle go to the bottle");
  status("t1", "waffle", TASK_IN_PROGRESS);
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  brain->on_tick();
  EXPECT_FALSE(ports.said("Watchdog")) << "off";
  options.watchdog = std::chrono::milliseconds(20);
  start(options);  // the same journal: the step is still in progress
  status("t1", "waffle", TASK_COMPLETED);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  brain->on_tick();
  EXPECT_FALSE(ports.said("Watchdog")) << ports.chat_dump();
}

TEST_F(Fixture, ThePlanKeepsOnlyTheNewestFinishedGoalsAlsoAfterARestart) {
  BrainOptions options;
  options.live_finished_goals = 2;
  start(options);
  for (int i = 1; i <= 6; ++i) {
    const std::string n = std::to_string(i);
    ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to p" + n, {}, "new1")}));
    say("c" + n, "waffle go to p" + n);
    status("t" + n, "waffle", TASK_COMPLETED);
  }
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"burger"}, "go to home", {}, "new1")}));
  say("c7", "burger go home");  // g7 stays live: unfinished
  const Plan live = ports.plans.back();
  std::vector<std::string> goals;
  for (const PlanGoal& goal : live.goals()) goals.push_back(goal.id());
  EXPECT_EQ(goals, (std::vector<std::string>{"g5", "g6", "g7"}));
  EXPECT_EQ(live.retired_goals(), 4u);
  EXPECT_EQ(live.steps().size(), 3u);
  const std::string context = ports.requests.back().context_json();
  EXPECT_EQ(context.find("go to p1"), std::string::npos) << "a retired goal is not in the planning context";
  start(options);  // as after kill -9: replaying the journal retires the same goals
  const Plan recovered = ports.plans.back();
  goals.clear();
  for (const PlanGoal& goal : recovered.goals()) goals.push_back(goal.id());
  EXPECT_EQ(goals, (std::vector<std::string>{"g5", "g6", "g7"}));
  EXPECT_EQ(recovered.retired_goals(), 4u);
  say("c3", "waffle go to p3");  // a retired goal's command is still known as accepted
  EXPECT_EQ(ports.requests.size(), 7u);
}


// Waffle's move is planned, dispatched and reported COMPLETED (stamped now), then
// the next command comes before any state from after it. Returns the status.
TaskStatus command_right_after_a_finished_move(Fixture& f) {
  f.ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  f.say("c1", "waffle go to the bottle");
  TaskStatus done;
  done.task_id("t1");
  done.robot("waffle");
  done.state(TASK_COMPLETED);
  done.stamp(wall_now_s());
  f.brain->on_status(done);  // overtook the state that shows waffle at the bottle
  f.ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go home", {}, "new1")}));
  f.say("c2", "waffle go home");
  return done;
}

TEST_F(Fixture, ACommandRightAfterAStepFinishedWaitsForTheRobotsStateFromAfterIt) {
  const TaskStatus done = command_right_after_a_finished_move(*this);
  EXPECT_EQ(ports.requests.size(), 1u) << "planned against the state from before the move";
  RobotState moved;
  moved.robot("waffle");
  for (const auto& spec : testing::hardware().robots) {
    if (spec.name == "waffle") moved.type(spec.type);
  }
  moved.mode("idle");
  moved.available(true);
  Pose2D at_bottle;
  at_bottle.x(1.5);
  moved.pose(at_bottle);
  moved.stamp(done.stamp() - 1.0);  // an older state changes nothing
  brain->on_robot_state(moved);
  EXPECT_EQ(ports.requests.size(), 1u);
  moved.stamp(done.stamp() + 0.001);
  brain->on_robot_state(moved);
  ASSERT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
  EXPECT_NE(ports.requests.back().context_json().find("1.5"), std::string::npos) << "planned from the fresh pose";
  EXPECT_FALSE(ports.said("Waiting for")) << "a wait of milliseconds is not worth a chat message";
}

TEST_F(Fixture, TheWaitForAFreshStateIsBounded) {
  BrainOptions options;
  options.fresh_state_wait = std::chrono::milliseconds(30);
  start(options);
  command_right_after_a_finished_move(*this);
  EXPECT_EQ(ports.requests.size(), 1u);
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  brain->on_tick();
  EXPECT_EQ(ports.requests.size(), 2u) << "planned with the last state once the wait is over";
}


// Every effect others see finds the journal on disk; far fewer fdatasyncs than records.
struct DurabilityCheckingPorts : ScriptedPorts {
  const Journal* journal = nullptr;
  int effects_before_sync = 0;
  std::vector<int64_t> syncs_at_assign;  // the journal's fdatasyncs so far, at each assignment
  void check() {
    if (journal != nullptr && journal->unsynced()) ++effects_before_sync;
  }
  void assign(const TaskAssignment& a) override {
    check();
    syncs_at_assign.push_back(static_cast<int64_t>(journal->syncs()));
    ScriptedPorts::assign(a);
  }
  void chat(const ChatMessage& m) override {
    check();
    ScriptedPorts::chat(m);
  }
  void publish(const Plan& p) override {
    check();
    ScriptedPorts::publish(p);
  }
};

// A brain on a real journal, synced before effects; every robot idle.
class BrainDurability : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = fs::temp_directory_path() /
            ("comuros-brain-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
             std::to_string(getpid()));
    fs::remove(path_);
    auto opened = Journal::open(path_, JournalSync::kBeforeEffects);
    ASSERT_TRUE(opened) << opened.error().message;
    journal = std::move(*opened);
    ports.journal = journal.get();
    brain = std::make_unique<Brain>(testing::hardware(), BrainOptions{}, *journal, ports);
    brain->recover();
    for (const auto& spec : testing::hardware().robots) {
      RobotState state;
      state.robot(spec.name);
      state.type(spec.type);
      state.mode("idle");
      state.available(true);
      brain->on_robot_state(state);
    }
  }
  void TearDown() override {
    brain.reset();
    journal.reset();
    fs::remove(path_);
  }
  void say(const std::string& id, const std::string& text) {
    UserCommand command;
    command.id(id);
    command.kind(COMMAND_SAY);
    command.source("user");
    command.text(text);
    brain->on_command(command);
  }

  DurabilityCheckingPorts ports;
  std::unique_ptr<Journal> journal;
  std::unique_ptr<Brain> brain;  // uses the two above

 private:
  fs::path path_;
};

TEST_F(BrainDurability, NothingLeavesTheTaskManagerBeforeItsRecordsAreOnDisk) {
  ports.replies.push_back(plan_json("new1", "sequential",
                                    {step_json("s1", "task", {"robot_dog"}, "sit", {}, "new1"),
                                     step_json("s2", "task", {"waffle"}, "go to robot_dog", {"s1"}, "new1")}));
  say("c1", "load the dog");
  for (const ChatMessage& message : std::vector<ChatMessage>(ports.chats)) brain->on_chat(message);  // journaled as seen
  TaskStatus done;
  done.task_id("t1");
  done.robot("robot_dog");
  done.state(TASK_COMPLETED);
  brain->on_status(done);
  ASSERT_EQ(ports.assigned("waffle"), std::vector<std::string>{"t2:go to robot_dog"}) << ports.chat_dump();
  EXPECT_EQ(ports.effects_before_sync, 0);
  EXPECT_LT(journal->syncs(), journal->last_seq()) << "one fdatasync per batch, not per record";
}

// The steps of one dispatch are journaled together and synced once, then all
// sent: a dispatch to N robots must not wait on N fdatasyncs.
TEST_F(BrainDurability, TheStepsOfOneDispatchAreSyncedOnceAndThenAllSent) {
  ports.replies.push_back(plan_json("new1", "independent",
                                    {step_json("s1", "task", {"robot_dog"}, "sit", {}, "new1"),
                                     step_json("s2", "task", {"waffle"}, "go to the bottle", {}, "new1")}));
  say("c1", "dog sit, waffle to the bottle");
  ASSERT_EQ(ports.syncs_at_assign.size(), 2u) << ports.chat_dump();
  EXPECT_EQ(ports.syncs_at_assign.front(), ports.syncs_at_assign.back()) << "a sync between two assignments";
  EXPECT_EQ(ports.effects_before_sync, 0);
}

}  // namespace
}  // namespace comuros::task_manager
