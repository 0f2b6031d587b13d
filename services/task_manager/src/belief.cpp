#include "comuros/task_manager/belief.h"

namespace comuros::task_manager {

using nlohmann::json;

Belief::Belief(const scenario::Scenario& scenario, bool assume_available)
    : scenario_(scenario), assume_available_(assume_available) {}

bool Belief::available(const std::string& robot) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto found = robots_.find(robot);
  return found != robots_.end() && found->second.available();
}

void Belief::on_robot_state(const RobotState& state) {
  std::lock_guard<std::mutex> lock(mutex_);
  robots_[state.robot()] = state;
}

double Belief::state_stamp(const std::string& robot) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = robots_.find(robot);
  return found == robots_.end() ? 0.0 : found->second.stamp();
}

void Belief::on_robot_gone(const std::string& robot) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto found = robots_.find(robot);
  if (found != robots_.end()) found->second.available(false);
}

void Belief::on_observations(const std::vector<Observation>& observations) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Observation& observation : observations) {
    if (!observation.object().empty()) observed_[observation.object()] = observation;
  }
}

bool Belief::known(const std::string& robot) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return robots_.count(robot) > 0;
}

json Belief::robots_json(const std::function<std::string(const std::string&)>& running_step) const {
  std::lock_guard<std::mutex> lock(mutex_);
  json robots = scenario::robots_json(scenario_);
  for (json& robot : robots) {
    const std::string name = robot["name"];
    json state = {{"available", assume_available_}, {"busy", false}, {"current_step", ""}};
    const std::string step = running_step(name);
    state["busy"] = !step.empty();
    state["current_step"] = step;
    auto found = robots_.find(name);
    if (found != robots_.end()) {
      const RobotState& live = found->second;
      json descriptors = json::object();
      for (const KeyValue& pair : live.descriptors()) descriptors[pair.key()] = pair.value();
      state["pose"] = {live.pose().x(), live.pose().y(), live.pose().theta()};
      state["descriptors"] = descriptors;
      state["carrying"] = live.carrying();
      state["holding"] = live.holding();
      state["battery"] = live.battery();
      state["mode"] = live.mode();
      state["available"] = live.available();
    } else {
      const scenario::RobotSpec* spec = scenario_.robot(name);
      state["pose"] = {spec->start[0], spec->start[1], spec->start[2]};
      state["descriptors"] = json::object();
      state["carrying"] = json::array();
      state["holding"] = json::array();
      state["initial_state"] = spec->initial_state;
    }
    robot["state"] = state;
  }
  return robots;
}

json Belief::objects_json() const {
  std::lock_guard<std::mutex> lock(mutex_);
  json all = scenario::objects_json(scenario_);
  json objects = json::array();
  for (json& object : all) {
    const std::string name = object["name"];
    // What the team has not found yet is not part of what it knows.
    const scenario::ObjectSpec* spec = scenario_.object(name);
    if (spec != nullptr && !spec->known && observed_.count(name) == 0) continue;
    objects.push_back(std::move(object));
  }
  for (json& object : objects) {
    const std::string name = object["name"];
    if (auto seen = observed_.find(name); seen != observed_.end()) {
      const Observation& observation = seen->second;
      object["on"] = observation.support().empty() ? "floor" : observation.support();
      if (observation.has_position()) object["position"] = {observation.x(), observation.y()};
    }
    // What robots report carrying or holding is the strongest evidence; an
    // object a robot was believed to carry but no longer reports is unknown.
    bool located = false;
    for (const auto& [robot, state] : robots_) {
      for (const std::string& carried : state.carrying()) {
        if (carried == name) {
          // Members of a formation report the team's load: it rides on the team.
          const scenario::TeamSpec* team = scenario_.team_of(robot);
          object["on"] = team != nullptr ? team->name : robot;
          object["position"] = nullptr;
          located = true;
        }
      }
      for (const std::string& held : state.holding()) {
        if (held == name) {
          object["on"] = "held:" + robot;
          object["position"] = nullptr;
          located = true;
        }
      }
    }
    const std::string on = object["on"];
    if (!located && on != "floor" && robots_.count(on) > 0 && observed_.count(name) == 0) {
      object["on"] = "unknown";
    }
    if (!located && on.rfind("held:", 0) == 0 && observed_.count(name) == 0) object["on"] = "unknown";
  }
  return objects;
}

}  // namespace comuros::task_manager
