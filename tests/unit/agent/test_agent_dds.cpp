// The real agent class over DDS in one process: a fake LLM gateway and a fake
// driver answer through Repliers; the test plays the task manager.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <thread>

#include "comuros/agent/dds_agent.h"
#include "comuros/testing/isolation.h"
#include "fake_ports.h"

namespace comuros::agent {
namespace {

using namespace std::chrono_literals;
using comuros::testing::eventually;

class StatusLog {
 public:
  void add(const TaskStatus& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    seen_.push_back(status);
  }
  bool saw(const std::string& task, TaskState state) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& status : seen_) {
      if (status.task_id() == task && status.state() == state) return true;
    }
    return false;
  }
  std::string detail(const std::string& task, TaskState state) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& status : seen_) {
      if (status.task_id() == task && status.state() == state) return status.detail();
    }
    return "";
  }

 private:
  std::mutex mutex_;
  std::vector<TaskStatus> seen_;
};

TEST(AgentOverDds, RunsAnAssignmentAndHonoursAStop) {
  const auto isolation = comuros::testing::make_isolation();
  dds::Participant world(comuros::testing::participant_options(isolation, "world"));

  // Fake gateway: a fixed program per task text.
  std::atomic<int> llm_requests{0};
  std::string last_route;
  std::mutex route_mutex;
  dds::Replier<LlmRequest, LlmReply> gateway(
      world, topics::kLlmRequest, topics::kLlmReply, [&](const LlmRequest& request, auto reply) {
        ++llm_requests;
        {
          std::lock_guard<std::mutex> lock(route_mutex);
          last_route = request.route();
        }
        const auto context = nlohmann::json::parse(request.context_json());
        LlmReply answer;
        answer.ok(request.route() == "robot_code");
        answer.content(context["task"] == "go far" ? "```lua\ngo_to({40, 0})\n```" : "```lua\ngo_to('bottle')\n```");
        reply(answer);
      });

  // Fake driver: go_to to a point "takes forever" until cancelled; everything else succeeds.
  std::mutex driver_mutex;
  std::map<std::string, dds::Replier<DriverGoal, DriverResult>::Reply> long_goals;
  std::vector<DriverCancel> cancels;
  std::vector<std::pair<dds::Replier<DriverGoal, DriverResult>::Reply, DriverResult>> held_goals;
  dds::Replier<DriverGoal, DriverResult> driver(
      world, topics::driver_topics("waffle").goal, topics::driver_topics("waffle").result,
      [&](const DriverGoal& goal, auto reply) {
        DriverResult result;
        result.robot(goal.robot());
        result.goal_id(goal.goal_id());
        if (goal.args().size() == 1 && goal.args()[0].kind() == ARG_POINT) {
          std::lock_guard<std::mutex> lock(driver_mutex);
          long_goals.emplace(goal.goal_id(), reply);
          return;
        }
        const bool valid = goal.robot() == "waffle" && goal.args().size() == 1 && goal.args()[0].name() == "target" &&
                           goal.args()[0].kind() == ARG_STRING;
        if (valid) {
          // Held until the test has seen IN_PROGRESS: task status keeps the latest
          // sample per task, so an instant success could replace IN_PROGRESS in flight.
          std::lock_guard<std::mutex> lock(driver_mutex);
          held_goals.emplace_back(reply, result);
          return;
        }
        result.code(DRIVER_REJECTED);
        reply(result);
      });
  dds::Reader<DriverCancel> cancel_reader(world, topics::driver_topics("waffle").cancel, [&](const DriverCancel& cancel) {
    std::lock_guard<std::mutex> lock(driver_mutex);
    cancels.push_back(cancel);
    auto found = long_goals.find(cancel.goal_id());
    if (found != long_goals.end()) {
      DriverResult result;
      result.robot(cancel.robot());
      result.goal_id(cancel.goal_id());
      result.code(DRIVER_CANCELLED);
      result.message(cancel.reason());
      found->second(result);
      long_goals.erase(found);
    }
  });

  StatusLog statuses;
  dds::Reader<TaskStatus> status_reader(world, topics::kTaskStatus, [&](const TaskStatus& s) { statuses.add(s); });
  std::atomic<int> robot_states{0};
  dds::Reader<RobotState> state_reader(world, topics::kRobotState, [&](const RobotState& s) {
    if (s.robot() == "waffle") ++robot_states;
  });
  dds::Writer<TaskAssignment> assignments(world, topics::kTaskAssignment);
  dds::Writer<DriverState> driver_states(world, topics::driver_topics("waffle").state);

  dds::Participant agent_side(comuros::testing::participant_options(isolation, "agent"));
  DdsAgent agent(agent_side, testing::waffle_config());

  ASSERT_TRUE(assignments.wait_for_readers(1, 10s));
  DriverState state;
  state.robot("waffle");
  state.pose().x(0.6);
  state.battery(0.9);
  ASSERT_TRUE(driver_states.write(state));
  ASSERT_TRUE(eventually([&] { return robot_states.load() > 0; }, 10s));
  // Like a real driver, the fake one writes its state at least once a second
  // (an agent takes 2.5 s of silence as its driver gone).
  std::atomic<bool> driver_stopping{false};
  std::thread heartbeat([&] {
    while (!driver_stopping) {
      (void)driver_states.write(state);
      std::this_thread::sleep_for(200ms);
    }
  });
  struct JoinHeartbeat {
    std::atomic<bool>& stopping;
    std::thread& thread;
    ~JoinHeartbeat() {
      stopping = true;
      thread.join();
    }
  } join_heartbeat{driver_stopping, heartbeat};

  TaskAssignment first;
  first.robot("waffle");
  first.assignment_id("as-1");
  first.kind(STEP_TASK);
  first.task_id("step-1");
  first.text("go to the bottle");
  ASSERT_TRUE(assignments.write(first));
  ASSERT_TRUE(eventually([&] { return statuses.saw("step-1", TASK_IN_PROGRESS); }, 30s));
  EXPECT_FALSE(statuses.saw("step-1", TASK_COMPLETED));  // the driver has not answered yet
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> lock(driver_mutex);
    return !held_goals.empty();
  }, 30s));
  {
    std::lock_guard<std::mutex> lock(driver_mutex);
    for (auto& [reply, result] : held_goals) {
      result.code(DRIVER_OK);
      reply(result);
    }
    held_goals.clear();
  }
  ASSERT_TRUE(eventually([&] { return statuses.saw("step-1", TASK_COMPLETED); }, 30s));
  EXPECT_EQ(statuses.detail("step-1", TASK_COMPLETED), "done: go_to(bottle)");
  {
    std::lock_guard<std::mutex> lock(route_mutex);
    EXPECT_EQ(last_route, "robot_code");
  }

  TaskAssignment far = first;
  far.assignment_id("as-2");
  far.task_id("step-2");
  far.text("go far");
  ASSERT_TRUE(assignments.write(far));
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> lock(driver_mutex);
    return !long_goals.empty();
  }, 30s));
  TaskAssignment stop = first;
  stop.assignment_id("as-3");
  stop.kind(STEP_STOP);
  stop.task_id("stop-1");
  stop.text("STOP");
  ASSERT_TRUE(assignments.write(stop));
  ASSERT_TRUE(eventually([&] { return statuses.saw("stop-1", TASK_COMPLETED); }, 30s));
  EXPECT_TRUE(statuses.saw("step-2", TASK_INTERRUPTED));
  EXPECT_EQ(statuses.detail("step-2", TASK_INTERRUPTED), "stopped by task manager");
  EXPECT_FALSE(statuses.saw("step-2", TASK_COMPLETED));
  {
    std::lock_guard<std::mutex> lock(driver_mutex);
    ASSERT_EQ(cancels.size(), 1u);
    EXPECT_EQ(cancels[0].robot(), "waffle");
    EXPECT_EQ(cancels[0].reason(), "stop requested");
    EXPECT_FALSE(cancels[0].goal_id().empty());
    EXPECT_TRUE(long_goals.empty());  // the cancel reached the running goal
  }
  EXPECT_EQ(llm_requests.load(), 2);
  agent.stop();
}

// The agent requests a deadline on its driver's state: when the driver falls
// silent (killed, hung, cut off) the robot's state says "driver_gone", not
// available, and keeps coming (the task manager must not take the agent for
// dead); when the driver writes again the robot is available again.
TEST(AgentOverDds, ASilentDriverIsReportedAndItsReturnToo) {
  const auto isolation = comuros::testing::make_isolation();
  dds::Participant world(comuros::testing::participant_options(isolation, "world"));
  std::mutex mutex;
  std::vector<RobotState> seen;
  dds::Reader<RobotState> state_reader(world, topics::kRobotState, [&](const RobotState& s) {
    std::lock_guard<std::mutex> lock(mutex);
    if (s.robot() == "waffle") seen.push_back(s);
  });
  auto count = [&](bool available) {
    std::lock_guard<std::mutex> lock(mutex);
    return std::count_if(seen.begin(), seen.end(), [&](const RobotState& s) { return s.available() == available; });
  };
  dds::Writer<DriverState> driver_states(world, topics::driver_topics("waffle").state);

  dds::Participant agent_side(comuros::testing::participant_options(isolation, "agent"));
  DdsAgentOptions options;
  options.driver_silence = topics::kDriverStateDeadline;  // the shortest the topic allows
  DdsAgent agent(agent_side, testing::waffle_config(), options);

  ASSERT_TRUE(driver_states.wait_for_readers(1, 10s));
  DriverState state;
  state.robot("waffle");
  state.battery(0.9);
  ASSERT_TRUE(driver_states.write(state));
  ASSERT_TRUE(eventually([&] { return count(true) > 0; }, 10s));
  // Then silence: the deadline is missed once a period, each miss re-sent.
  ASSERT_TRUE(eventually([&] { return count(false) >= 2; }, 15s));
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(seen.back().mode(), "driver_gone");
    EXPECT_TRUE(seen.back().current_task().empty());
  }
  const auto available_before = count(true);
  ASSERT_TRUE(driver_states.write(state));
  ASSERT_TRUE(eventually([&] { return count(true) > available_before; }, 10s));
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_TRUE(seen.back().available());
  EXPECT_EQ(seen.back().mode(), "idle");
}

}  // namespace
}  // namespace comuros::agent
