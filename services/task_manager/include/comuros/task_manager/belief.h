// What the task manager believes about the world: the robots' live states
// (from their agents) and where objects are (scenario, robots' carriers and
// grippers, and observations in relevant events). Thread-safe.
#pragma once

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <comuros_idl/Event.h>
#include <comuros_idl/Robot.h>

#include "comuros/scenario/scenario.h"

namespace comuros::task_manager {

class Belief {
 public:
  // `assume_available`: robots that never reported a state count as available
  // in their initial state (offline planning with `comuros plan`); otherwise
  // they are unavailable until their agent reports.
  explicit Belief(const scenario::Scenario& scenario, bool assume_available = false);

  void on_robot_state(const RobotState& state);
  void on_robot_gone(const std::string& robot);
  void on_observations(const std::vector<Observation>& observations);

  bool known(const std::string& robot) const;
  bool available(const std::string& robot) const;
  // The stamp (the robot's clock) of its latest state; 0 if none.
  double state_stamp(const std::string& robot) const;
  // Robots as the planner context wants them, with `busy`/`current_step` from the caller.
  nlohmann::json robots_json(const std::function<std::string(const std::string&)>& running_step) const;
  nlohmann::json objects_json() const;

 private:
  const scenario::Scenario& scenario_;
  bool assume_available_;
  mutable std::mutex mutex_;
  std::map<std::string, RobotState> robots_;
  std::map<std::string, Observation> observed_;  // newest observation per object
};

}  // namespace comuros::task_manager
