// Shared helpers for the planning tests: fixture loading and robot types.
// Fixtures leave out properties/primitives; with_types() fills them from
// robots/types/<type>.json, so the tests exercise the real type files.
#pragma once

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "comuros/planning/command_parser.h"
#include "comuros/planning/grounding.h"

namespace comuros::planning::testing {

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return nlohmann::json::parse(ss.str());
}

inline nlohmann::json robot_type(const std::string& type) {
  return read_json(std::string(COMUROS_ROBOT_TYPES) + "/" + type + ".json");
}

inline nlohmann::json with_types(nlohmann::json ctx) {
  for (auto& r : ctx["robots"]) {
    nlohmann::json t = robot_type(r["type"].get<std::string>());
    if (!r.contains("properties")) r["properties"] = t["properties"];
    if (!r.contains("primitives")) r["primitives"] = t["primitives"];
  }
  return ctx;
}

inline nlohmann::json fixture(const std::string& name) {
  return with_types(read_json(std::string(COMUROS_PLANNING_FIXTURES) + "/" + name));
}

// The step with this task text for this robot, or null.
inline const nlohmann::json* find_step(const nlohmann::json& plan, const std::string& robot, const std::string& task) {
  for (const auto& s : plan["steps"])
    if (s["assignees"][0] == robot && s["task"] == task) return &s;
  return nullptr;
}

inline Clause go_to(const std::string& robot, const std::string& target) {
  Clause go;
  go.verb = Verb::kGo;
  go.robot = robot;
  go.target = target;
  return go;
}

// The canonical recovery's goals: waffle goes to the bottle, robot_dog carries
// the green object to (4,0).
inline std::vector<PlanningGoal> recovery_goals() {
  Clause carry;
  carry.verb = Verb::kCarry;
  carry.robot = "robot_dog";
  carry.object = "green_object";
  carry.target = "(4,0)";
  return {{{go_to("waffle", "bottle")}}, {{carry}}};
}

}  // namespace comuros::planning::testing
