#include <gtest/gtest.h>

#include <limits>
#include <thread>

#include "comuros/testing/isolation.h"
#include "fake_ports.h"

namespace comuros::agent {
namespace {

using namespace std::chrono_literals;
using comuros::testing::eventually;

AgentConfig config() { return testing::waffle_config(); }

DriverState waffle_at(double x, double battery = 0.5) {
  DriverState state;
  state.robot("waffle");
  state.pose().x(x);
  state.battery(battery);
  return state;
}

TaskAssignment assignment(const std::string& id, StepKind kind, const std::string& task_id, const std::string& text,
                          const std::string& robot = "waffle") {
  TaskAssignment a;
  a.robot(robot);
  a.assignment_id(id);
  a.kind(kind);
  a.task_id(task_id);
  a.text(text);
  return a;
}

TEST(AgentCore, RunsATaskAndReportsInProgressThenCompleted) {
  testing::FakeLlmPort llm({"```lua\ngo_to('bottle')\n```"});
  testing::FakeDriverPort driver;
  testing::RecordingOutputs outputs;
  AgentCore agent(config(), llm, driver, outputs);
  agent.on_assignment(assignment("a1", STEP_TASK, "s1", "go to the bottle"));
  agent.on_assignment(assignment("a1", STEP_TASK, "s1", "go to the bottle"));     // repeat: ignored
  agent.on_assignment(assignment("a2", STEP_TASK, "s9", "not mine", "burger"));  // other robot: ignored
  ASSERT_TRUE(eventually([&] { return outputs.last_state("s1") == TASK_COMPLETED; }, 10s));
  const auto statuses = outputs.statuses_copy();
  ASSERT_GE(statuses.size(), 2u);
  EXPECT_EQ(statuses.front().state(), TASK_IN_PROGRESS);
  EXPECT_EQ(statuses.front().assignment_id(), "a1");
  EXPECT_EQ(outputs.last_detail("s1"), "done: go_to(bottle)");
  EXPECT_EQ(driver.snapshot(), (std::vector<std::string>{"go_to(bottle)"}));
  EXPECT_EQ(llm.count(), 1u);
  EXPECT_EQ(outputs.last_state("s9"), -1);
  // The "done" chat line follows the status.
  ASSERT_TRUE(eventually([&] { return outputs.chats_copy().size() >= 2; }, 10s));
  const auto chats = outputs.chats_copy();
  ASSERT_EQ(chats.size(), 2u);
  EXPECT_EQ(chats[0].text(), "starting: go to the bottle");
  EXPECT_EQ(chats[1].text(), "done: go to the bottle");
  EXPECT_EQ(chats[1].role(), CHAT_ROBOT);
  EXPECT_EQ(chats[1].ref(), "s1");
  EXPECT_TRUE(outputs.states_copy().empty());  // no driver state yet: nothing invented
}

TEST(AgentCore, AsksOnceMoreWithTheErrorThenRunsTheCorrectedProgram) {
  testing::FakeLlmPort llm({"fly_to('bottle')", "go_to('bottle')"});
  testing::FakeDriverPort driver;
  testing::RecordingOutputs outputs;
  AgentCore agent(config(), llm, driver, outputs);
  agent.on_assignment(assignment("a1", STEP_TASK, "s1", "go to the bottle"));
  ASSERT_TRUE(eventually([&] { return outputs.last_state("s1") == TASK_COMPLETED; }, 10s));
  ASSERT_EQ(llm.count(), 2u);
  const std::string error = llm.requests[1].second["previous_error"];
  EXPECT_NE(error.find("'fly_to'"), std::string::npos) << error;
  const std::string user = llm.requests[1].first[1]["content"];
  EXPECT_NE(user.find(error), std::string::npos);
  EXPECT_EQ(llm.requests[0].second["previous_error"], "");
}

TEST(AgentCore, TwoInvalidProgramsAreFailedWithTheReason) {
  testing::FakeLlmPort llm({"fly_to('bottle')", "go_to(42)"});
  testing::FakeDriverPort driver;
  testing::RecordingOutputs outputs;
  AgentCore agent(config(), llm, driver, outputs);
  agent.on_assignment(assignment("a1", STEP_TASK, "s1", "go to the bottle"));
  ASSERT_TRUE(eventually([&] { return outputs.last_state("s1") == TASK_FAILED; }, 10s));
  EXPECT_EQ(llm.count(), 2u);
  EXPECT_NE(outputs.last_detail("s1").find("bad argument 1 (target)"), std::string::npos) << outputs.last_detail("s1");
  // The chat line follows the status (CI under ASan once read the chat in between).
  const bool told = eventually([&] {
    const auto chats = outputs.chats_copy();
    return !chats.empty() && chats.back().text().rfind("failed: go to the bottle: ", 0) == 0;
  }, 10s);
  const auto chats = outputs.chats_copy();
  EXPECT_TRUE(told) << (chats.empty() ? std::string("no chat") : chats.back().text());
}

TEST(AgentCore, AFailingPrimitiveIsNeverCompleted) {
  testing::FakeLlmPort llm({"go_to('green_object')\npick('green_object')"});
  testing::FakeDriverPort driver;
  driver.behaviour["pick"] = "fail:gripper blocked";
  testing::RecordingOutputs outputs;
  AgentCore agent(config(), llm, driver, outputs);
  agent.on_assignment(assignment("a1", STEP_TASK, "s1", "pick up the green object"));
  ASSERT_TRUE(eventually([&] { return outputs.last_state("s1") == TASK_FAILED; }, 10s));
  EXPECT_EQ(outputs.last_detail("s1"), "pick(green_object) failed: gripper blocked");
  EXPECT_EQ(llm.count(), 1u);  // a driver failure is not retried
}

TEST(AgentCore, StopInterruptsTheRunningTaskDropsQueuedOnesAndCompletes) {
  testing::FakeLlmPort llm({"go_to({4, 0})"});
  testing::FakeDriverPort driver;
  driver.behaviour["go_to"] = "block";
  testing::RecordingOutputs outputs;
  AgentCore agent(config(), llm, driver, outputs);
  agent.on_assignment(assignment("a1", STEP_TASK, "s1", "go to (4, 0)"));
  ASSERT_TRUE(driver.wait_blocked(10s));
  agent.on_assignment(assignment("a2", STEP_TASK, "s2", "go home"));
  agent.on_assignment(assignment("a3", STEP_STOP, "stop1", "STOP"));
  ASSERT_TRUE(eventually([&] { return outputs.last_state("stop1") == TASK_COMPLETED; }, 20s));
  EXPECT_EQ(outputs.last_state("s1"), TASK_INTERRUPTED);
  EXPECT_EQ(outputs.last_detail("s1"), "stopped by task manager");
  EXPECT_EQ(outputs.last_state("s2"), TASK_CANCELLED);
  EXPECT_EQ(driver.cancel_count, 1);
  EXPECT_EQ(driver.cancel_reason, "stop requested");
  // INTERRUPTED is reported before the stop step's COMPLETED.
  const auto statuses = outputs.statuses_copy();
  int interrupted_at = -1;
  int stop_at = -1;
  for (std::size_t i = 0; i < statuses.size(); ++i) {
    if (statuses[i].task_id() == "s1" && statuses[i].state() == TASK_INTERRUPTED) interrupted_at = static_cast<int>(i);
    if (statuses[i].task_id() == "stop1") stop_at = static_cast<int>(i);
  }
  EXPECT_LT(interrupted_at, stop_at);
}

TEST(AgentCore, StopWhileIdleCompletesAtOnce) {
  testing::FakeLlmPort llm({"go_to('a')"});
  testing::FakeDriverPort driver;
  testing::RecordingOutputs outputs;
  AgentCore agent(config(), llm, driver, outputs);
  agent.on_assignment(assignment("a1", STEP_STOP, "stop1", "STOP"));
  ASSERT_TRUE(eventually([&] { return outputs.last_state("stop1") == TASK_COMPLETED; }, 5s));
  EXPECT_EQ(driver.cancel_count, 0);
  EXPECT_EQ(llm.count(), 0u);
}

// Hostile input: a driver state with out-of-range values is never passed on as
// the robot's state; the last good one stays (docs/reliability.md).
TEST(AgentCore, DriverStatesWithOutOfRangeValuesAreDropped) {
  testing::FakeLlmPort llm({"go_to({4, 0})"});
  testing::FakeDriverPort driver;
  testing::RecordingOutputs outputs;
  AgentConfig every_state = config();
  every_state.moving_state_period = 0ms;  // the good state after the bad ones is a new pose
  AgentCore agent(every_state, llm, driver, outputs);
  DriverState good = waffle_at(1.0);
  agent.on_driver_state(good);
  std::vector<DriverState> bad(6, good);
  bad[0].pose().x(std::numeric_limits<double>::quiet_NaN());
  bad[1].pose().theta(std::numeric_limits<double>::infinity());
  bad[2].battery(-1.0);
  bad[3].battery(std::numeric_limits<double>::quiet_NaN());
  bad[4].carrying({std::string(100000, 'b')});
  bad[5].holding({"\xff"});
  for (const DriverState& state : bad) agent.on_driver_state(state);
  ASSERT_EQ(outputs.states_copy().size(), 1u);
  EXPECT_DOUBLE_EQ(outputs.states_copy()[0].pose().x(), 1.0);
  good.pose().x(2.0);
  agent.on_driver_state(good);
  ASSERT_EQ(outputs.states_copy().size(), 2u);
}

// A moving robot's new poses go out at most every moving_state_period; any
// other news at once, with the newest pose.
TEST(AgentCore, AMovingRobotsPosesArePublishedAtMostEveryPeriodAndOtherNewsAtOnce) {
  testing::FakeLlmPort llm({"go_to({4, 0})"});
  testing::FakeDriverPort driver;
  testing::RecordingOutputs outputs;
  AgentConfig throttled = config();
  throttled.moving_state_period = 1500ms;  // far longer than the calls below take
  AgentCore agent(throttled, llm, driver, outputs);
  agent.on_driver_state(waffle_at(1.0));
  agent.on_driver_state(waffle_at(1.1));
  agent.on_driver_state(waffle_at(1.2));
  EXPECT_EQ(outputs.states_copy().size(), 1u);
  DriverState loaded = waffle_at(1.3);
  loaded.carrying({"green_object"});
  agent.on_driver_state(loaded);  // it picked something up: at once
  auto states = outputs.states_copy();
  ASSERT_EQ(states.size(), 2u);
  EXPECT_DOUBLE_EQ(states.back().pose().x(), 1.3);
  ASSERT_EQ(states.back().carrying().size(), 1u);
  DriverState moved = loaded;
  moved.pose().x(1.4);
  agent.on_driver_state(moved);
  EXPECT_EQ(outputs.states_copy().size(), 2u);
  std::this_thread::sleep_for(1600ms);
  moved.pose().x(1.5);
  agent.on_driver_state(moved);  // the period has passed
  states = outputs.states_copy();
  ASSERT_EQ(states.size(), 3u);
  EXPECT_DOUBLE_EQ(states.back().pose().x(), 1.5);
}

// Without its driver the robot can do nothing: the agent says so (and keeps
// saying so at each call, so that its state does not go silent), and the
// driver's next state, even an unchanged one, makes it available again.
TEST(AgentCore, AGoneDriverMakesTheRobotUnavailableUntilItsNextState) {
  testing::FakeLlmPort llm({"go_to({4, 0})"});
  testing::FakeDriverPort driver;
  testing::RecordingOutputs outputs;
  AgentCore agent(config(), llm, driver, outputs);
  const DriverState state = waffle_at(1.0);
  agent.on_driver_gone("its driver is silent");  // no driver state yet: nothing to report from
  EXPECT_TRUE(outputs.states_copy().empty());
  agent.on_driver_state(state);
  agent.on_driver_gone("its driver is silent");
  agent.on_driver_gone("its driver is silent");
  auto states = outputs.states_copy();
  ASSERT_EQ(states.size(), 3u);
  for (std::size_t i = 1; i < states.size(); ++i) {
    EXPECT_FALSE(states[i].available());
    EXPECT_EQ(states[i].mode(), "driver_gone");
    EXPECT_DOUBLE_EQ(states[i].pose().x(), 1.0);  // the last known pose
  }
  agent.on_driver_state(state);  // unchanged, yet it is back
  states = outputs.states_copy();
  ASSERT_EQ(states.size(), 4u);
  EXPECT_TRUE(states.back().available());
  EXPECT_EQ(states.back().mode(), "idle");
}

TEST(AgentCore, RobotStateComesFromTheDriverPlusModeAndTask) {
  testing::FakeLlmPort llm({"go_to({4, 0})"});
  testing::FakeDriverPort driver;
  driver.behaviour["go_to"] = "block";
  testing::RecordingOutputs outputs;
  AgentCore agent(config(), llm, driver, outputs);
  DriverState state;
  state.robot("waffle");
  state.pose().x(1.0);
  state.pose().y(2.0);
  state.carrying({"box"});
  state.battery(0.5);
  agent.on_driver_state(state);
  agent.on_driver_state(state);  // unchanged: not republished
  DriverState other = state;
  other.robot("burger");
  agent.on_driver_state(other);  // not ours
  ASSERT_EQ(outputs.states_copy().size(), 1u);
  RobotState first = outputs.states_copy()[0];
  EXPECT_EQ(first.robot(), "waffle");
  EXPECT_EQ(first.type(), "diff_drive_arm");
  EXPECT_EQ(first.mode(), "idle");
  EXPECT_DOUBLE_EQ(first.pose().y(), 2.0);
  EXPECT_EQ(first.carrying(), (std::vector<std::string>{"box"}));
  EXPECT_DOUBLE_EQ(first.battery(), 0.5);
  EXPECT_TRUE(first.available());
  agent.on_assignment(assignment("a1", STEP_TASK, "s1", "go"));
  ASSERT_TRUE(driver.wait_blocked(10s));
  auto states = outputs.states_copy();
  EXPECT_EQ(states.back().mode(), "busy");
  EXPECT_EQ(states.back().current_task(), "s1");
  agent.stop();  // shutting down interrupts the program
  EXPECT_EQ(outputs.last_state("s1"), TASK_INTERRUPTED);
  states = outputs.states_copy();
  EXPECT_EQ(states.back().mode(), "offline");
  EXPECT_FALSE(states.back().available());
}

}  // namespace
}  // namespace comuros::agent
