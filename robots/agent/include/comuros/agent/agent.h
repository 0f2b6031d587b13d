// The robot agent's logic, independent of DDS: takes task assignments, asks
// the LLM for a program, checks and runs it one command at a time on its own
// worker thread (command_run.h), reports honest task status, chat lines and
// robot state. A step that resumes a goal (TaskAssignment.resumes) resumes the
// interrupted primitive at the driver.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <comuros_idl/Chat.h>
#include <comuros_idl/Driver.h>
#include <comuros_idl/Robot.h>
#include <comuros_idl/Task.h>
#include <nlohmann/json.hpp>

#include "comuros/recent_ids.h"
#include "comuros/agent/command_run.h"
#include "comuros/agent/prompt.h"
#include "comuros/agent/runner.h"
#include "comuros/expected.h"

namespace comuros::agent {

// Where the agent reports.
class AgentOutputs {
 public:
  virtual ~AgentOutputs() = default;
  virtual void task_status(const TaskStatus& status) = 0;
  virtual void chat(const ChatMessage& message) = 0;
  virtual void robot_state(const RobotState& state) = 0;
};

struct AgentConfig {
  RobotProfile robot;
  nlohmann::json world = nlohmann::json::object();  // world_context()
  SandboxLimits limits;
  // A robot state whose only news is the pose (or battery) is published at
  // most this often; 0 (the default): every driver state that changed. Off by
  // default: with 250 ms the multi-host rejoin test failed 2 CI runs of 4 and
  // 1 local run of 4 (0 of 6 without); not understood yet (docs/multihost.md).
  std::chrono::milliseconds moving_state_period{0};
};

class AgentCore {
 public:
  AgentCore(AgentConfig config, LlmPort& llm, DriverPort& driver, AgentOutputs& outputs);
  ~AgentCore();  // stop()
  AgentCore(const AgentCore&) = delete;
  AgentCore& operator=(const AgentCore&) = delete;

  // From any thread (a DDS callback): cheap, never runs a program.
  void on_assignment(const TaskAssignment& assignment);
  void on_driver_state(const DriverState& state);
  // The robot's driver is gone or silent (`why`): the robot is reported not
  // available (mode "driver_gone") until the driver's next state. Called again
  // every deadline period while it stays silent, each time re-sent, so the
  // task manager hears of this robot although its driver is quiet.
  void on_driver_gone(const std::string& why);

  // Cancels the running program, drops queued commands, joins the worker.
  void stop();

  bool busy() const;

 private:
  struct CancelToken {
    std::atomic<bool> flag{false};
    std::mutex mutex;
    std::string reason;
    void cancel(const std::string& why) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!flag) reason = why;
      flag = true;
    }
    std::string why() {
      std::lock_guard<std::mutex> lock(mutex);
      return reason;
    }
  };
  struct Command {
    TaskAssignment assignment;
    std::shared_ptr<CancelToken> token = std::make_shared<CancelToken>();
    std::string stop_detail;  // STEP_STOP: what it stopped
  };

  void work();
  void execute_task(Command& command);
  void finish_stop(const Command& command);
  void publish_status(const TaskAssignment& assignment, TaskState state, const std::string& detail);
  void say(const std::string& text, const std::string& ref);
  void set_mode(const std::string& mode, const std::string& task);
  void publish_robot_state_locked();

  AgentConfig config_;
  LlmPort& llm_;
  AgentOutputs& outputs_;
  ProgramRunner runner_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::shared_ptr<Command>> queue_;
  std::shared_ptr<Command> current_;
  // Assignment ids, each run once: the task manager re-sends until acknowledged.
  RecentIds seen_{4096};
  bool stopping_ = false;

  std::mutex state_mutex_;
  std::optional<DriverState> driver_state_;
  std::chrono::steady_clock::time_point last_published_{};  // of the RobotState
  std::string mode_ = "idle";
  std::string current_task_;
  bool offline_ = false;
  bool driver_gone_ = false;

  std::thread worker_;  // last: started once everything above exists
};

}  // namespace comuros::agent
