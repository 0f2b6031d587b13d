// Fakes for the agent's ports, shared by the unit tests.
#pragma once

#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "comuros/agent/agent.h"
#include "comuros/agent/runner.h"

namespace comuros::agent::testing {

// Primitives behave by name: "fail:<message>" fails, "block" waits for a cancel.
class FakeDriverPort : public DriverPort {
 public:
  std::map<std::string, std::string> behaviour;  // primitive -> "ok" | "fail:..." | "block"

  PrimitiveResult execute(const DriverCall& call, const std::atomic<bool>& cancel) override {
    const std::string& goal_id = call.goal_id;
    const std::string& primitive = call.primitive;
    std::unique_lock<std::mutex> lock(mutex_);
    calls.push_back(describe_call(primitive, call.args));
    resumed.push_back(call.resume);
    running_goal_ = goal_id;
    const std::string what = behaviour.count(primitive) ? behaviour[primitive] : "ok";
    if (what.rfind("fail:", 0) == 0) return {false, what.substr(5), {}};
    if (what == "block") {
      blocked_ = true;
      changed_.notify_all();
      changed_.wait_for(lock, std::chrono::seconds(30), [&] { return cancelled_goal == goal_id || cancel.load(); });
      blocked_ = false;
      running_goal_.clear();
      return {false, "cancelled", {}};
    }
    running_goal_.clear();
    return {true, "", {}};
  }
  void cancel(const std::string& goal_id, const std::string& reason) override {
    std::lock_guard<std::mutex> lock(mutex_);
    cancelled_goal = goal_id;
    cancel_reason = reason;
    ++cancel_count;
    changed_.notify_all();
  }
  bool wait_blocked(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return blocked_; });
  }
  std::vector<std::string> snapshot() {
    std::lock_guard<std::mutex> lock(mutex_);
    return calls;
  }
  std::vector<bool> resumed_snapshot() {
    std::lock_guard<std::mutex> lock(mutex_);
    return resumed;
  }

  std::vector<std::string> calls;
  std::vector<bool> resumed;  // per call: sent with resume = true
  std::string cancelled_goal;
  std::string cancel_reason;
  int cancel_count = 0;

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  bool blocked_ = false;
  std::string running_goal_;
};

// Answers with the given programs in turn (the last one repeats).
class FakeLlmPort : public LlmPort {
 public:
  explicit FakeLlmPort(std::vector<std::string> replies) : replies_(std::move(replies)) {}
  Expected<std::string> generate(const nlohmann::json& messages, const nlohmann::json& context) override {
    std::lock_guard<std::mutex> lock(mutex_);
    requests.push_back({messages, context});
    if (replies_.empty()) return make_error(ErrorCode::kUnavailable, "no model");
    const std::size_t index = std::min(next_++, replies_.size() - 1);
    return replies_[index];
  }
  std::size_t count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return requests.size();
  }
  std::vector<std::pair<nlohmann::json, nlohmann::json>> requests;

 private:
  std::mutex mutex_;
  std::vector<std::string> replies_;
  std::size_t next_ = 0;
};

class RecordingOutputs : public AgentOutputs {
 public:
  void task_status(const TaskStatus& status) override {
    std::lock_guard<std::mutex> lock(mutex_);
    statuses.push_back(status);
  }
  void chat(const ChatMessage& message) override {
    std::lock_guard<std::mutex> lock(mutex_);
    chats.push_back(message);
  }
  void robot_state(const RobotState& state) override {
    std::lock_guard<std::mutex> lock(mutex_);
    states.push_back(state);
  }
  // The last state reported for a task, or -1.
  int last_state(const std::string& task_id) {
    std::lock_guard<std::mutex> lock(mutex_);
    int state = -1;
    for (const auto& status : statuses) {
      if (status.task_id() == task_id) state = static_cast<int>(status.state());
    }
    return state;
  }
  std::string last_detail(const std::string& task_id) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string detail;
    for (const auto& status : statuses) {
      if (status.task_id() == task_id) detail = status.detail();
    }
    return detail;
  }
  std::vector<TaskStatus> statuses_copy() {
    std::lock_guard<std::mutex> lock(mutex_);
    return statuses;
  }
  std::vector<ChatMessage> chats_copy() {
    std::lock_guard<std::mutex> lock(mutex_);
    return chats;
  }
  std::vector<RobotState> states_copy() {
    std::lock_guard<std::mutex> lock(mutex_);
    return states;
  }

  std::vector<TaskStatus> statuses;
  std::vector<ChatMessage> chats;
  std::vector<RobotState> states;

 private:
  std::mutex mutex_;
};

inline std::vector<Primitive> arm_primitives() {
  return {
      {"go_to", "Drive to a target.", {{"target", "target", "entity name or point"}}, "final pose", {"go somewhere"}},
      {"find", "Look for an object.", {{"object", "object", ""}}, "position", {}},
      {"pick", "Pick an object.", {{"object", "object", ""}}, "true", {"pick up a fallen object"}},
      {"place_on", "Place the held object.", {{"object", "object", ""}, {"target", "target", ""}}, "true", {}},
  };
}

// waffle, a diff-drive robot with an arm: the robot of most agent tests.
inline AgentConfig waffle_config() {
  AgentConfig config;
  config.robot.name = "waffle";
  config.robot.type = "diff_drive_arm";
  config.robot.primitives = arm_primitives();
  return config;
}

}  // namespace comuros::agent::testing
