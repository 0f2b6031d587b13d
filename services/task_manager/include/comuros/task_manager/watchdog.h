// The task manager's watchdog: a step IN_PROGRESS that shows no sign of
// progress (a status report, a change in one of its robots' state) for longer
// than its deadline is stalled. The brain says so in the chat, asks the user
// for help, and marks the step in the plan (PlanStep.detail) until it moves
// again. Derived from timing only, so it is not journaled: after a restart
// every step's clock starts again.
#pragma once

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include <comuros_idl/Robot.h>

#include "comuros/task_manager/mission.h"

namespace comuros::task_manager {

class Watchdog {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Watchdog(std::chrono::milliseconds deadline) : deadline_(deadline) {}

  bool enabled() const { return deadline_.count() > 0; }
  std::chrono::milliseconds deadline() const { return deadline_; }

  // A status report for the step.
  void on_status(const std::string& step_id, Clock::time_point now = Clock::now());
  // A robot's state: progress for its in-progress steps when it changed.
  void on_robot_state(const RobotState& state, const Mission& mission, Clock::time_point now = Clock::now());

  struct Change {
    std::string step_id;
    bool stalled;  // true: newly stalled; false: moving again
    std::chrono::milliseconds quiet;  // time without progress
  };
  // Follows the mission's in-progress steps; returns the steps that became
  // stalled or moved again since the last call.
  std::vector<Change> check(const Mission& mission, Clock::time_point now = Clock::now());

  // "no progress for N s (watchdog)" for a stalled step, "" otherwise.
  std::string flag(const std::string& step_id) const;

 private:
  struct Watched {
    Clock::time_point last_progress;
    bool progressed = false;  // since the last check
    bool stalled = false;
  };
  void progressed(const std::string& step_id, Clock::time_point now);

  std::chrono::milliseconds deadline_;
  std::map<std::string, Watched> steps_;           // in-progress step -> its clock
  std::map<std::string, std::string> signatures_;  // robot -> last state, as text
};

}  // namespace comuros::task_manager
