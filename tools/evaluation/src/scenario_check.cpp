#include "comuros/evaluation/scenario_check.h"

#include <algorithm>
#include <set>

#include "comuros/gateway/json_schema.h"
#include "comuros/json_file.h"
#include "comuros/paths.h"
#include "comuros/scenario/scenario.h"
#include "comuros/text.h"

namespace comuros::evaluation {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Schema problems come back as "$.a.b: what; $.c: what"; each becomes
// "FILE: a.b: what" so the person sees the file and the field.
void add_schema_problems(const fs::path& schema_file, const json& value, const std::string& file, ScenarioCheck& out) {
  auto schema = read_json_file(schema_file);
  if (!schema) {
    out.problems.push_back(schema_file.string() + ": cannot read the schema (" + schema.error().message +
                           "; set COMUROS_HOME to the source tree)");
    return;
  }
  if (Status valid = gateway::validate_json(*schema, value); !valid) {
    for (std::string problem : text::split(valid.error().message, ';')) {
      problem = text::trim(problem);
      if (problem.rfind("$.", 0) == 0) problem = problem.substr(2);
      else if (problem.rfind("$:", 0) == 0) problem = "(top level)" + problem.substr(1);
      out.problems.push_back(file + ": " + problem + " (schema " + schema_file.filename().string() + ")");
    }
  }
}

void check_config(const fs::path& file, const json& root, const fs::path& schema_dir, ScenarioCheck& out) {
  out.format = "comuros-config";
  add_schema_problems(schema_dir / "robot_config.schema.json", root, file.string(), out);
  auto robots = scenario::read_robot_config(file);
  if (!robots) {
    out.problems.push_back(robots.error().message);
    return;
  }
  for (const scenario::RobotSpec& robot : *robots) {
    out.robots.push_back(robot.name);
    for (const char* key : {"robot_capabilities", "robot_morphology", "robot_states"}) {
      const json section = root.value(key, json::object());
      if (!section.is_object() || !section.contains(robot.name)) {
        out.warnings.push_back(file.string() + ": " + key + "." + robot.name + ": missing (the planner gets nothing for it)");
      }
    }
  }
  for (const char* key : {"robot_capabilities", "robot_morphology", "robot_states"}) {
    const json section = root.value(key, json::object());
    if (!section.is_object()) continue;
    for (const auto& [name, ignored] : section.items()) {
      if (std::find(out.robots.begin(), out.robots.end(), name) == out.robots.end()) {
        // The original files have such leftovers (space_station describes an
        // inspection_drone it does not list); the loader ignores them.
        out.warnings.push_back(file.string() + ": " + key + "." + name + ": not in robot_names, ignored (a typo? add it to robot_names or remove it)");
      }
    }
  }
}

void check_native(const fs::path& file, const json& root, const fs::path& schema_dir, ScenarioCheck& out) {
  out.format = "comuros-scenario";
  add_schema_problems(schema_dir / "scenario.schema.json", root, file.string(), out);
  if (root.contains("robot_config") && root["robot_config"].is_string()) {
    const fs::path config = file.parent_path() / root["robot_config"].get<std::string>();
    auto config_json = read_json_file(config);
    if (!config_json) {
      out.problems.push_back(file.string() + ": robot_config: " + config_json.error().message);
      return;
    }
    add_schema_problems(schema_dir / "robot_config.schema.json", *config_json, config.string(), out);
  }
  if (!out.problems.empty()) return;  // the loader's first error would repeat a schema problem
  auto loaded = scenario::load(file.string());
  if (!loaded) {
    out.problems.push_back(file.string() + ": " + loaded.error().message);
    return;
  }
  std::set<std::string> types;
  for (const scenario::RobotSpec& robot : loaded->robots) {
    out.robots.push_back(robot.name);
    if (robot.capabilities.empty()) out.warnings.push_back(file.string() + ": robots." + robot.name + ": no capabilities text");
    if (!types.insert(robot.type).second) continue;
    const json definition = robot.type_definition;
    auto schema = read_json_file(schema_dir / "robot_type.schema.json");
    if (!schema) continue;  // already reported for the scenario schema's folder
    if (Status valid = gateway::validate_json(*schema, definition); !valid) {
      out.problems.push_back(file.string() + ": robots." + robot.name + ".type '" + robot.type + "': " + valid.error().message +
                             " (schema robot_type.schema.json)");
    }
  }
}

}  // namespace

json ScenarioCheck::to_json() const {
  return {{"file", file}, {"format", format}, {"robots", robots}, {"problems", problems}, {"warnings", warnings}};
}

ScenarioCheck check_scenario_file(const fs::path& path, const fs::path& schema_dir) {
  ScenarioCheck out;
  const fs::path file = fs::is_directory(path) ? path / "scenario.json" : path;
  out.file = file.string();
  out.format = "unknown";
  auto root = read_json_file(file);
  if (!root) {
    out.problems.push_back(root.error().message);
    return out;
  }
  if (!root->is_object()) {
    out.problems.push_back(file.string() + ": must be a JSON object");
  } else if (root->contains("robot_names")) {
    check_config(file, *root, schema_dir, out);
  } else if (root->contains("robots") || root->contains("robot_config")) {
    check_native(file, *root, schema_dir, out);
  } else {
    out.problems.push_back(file.string() +
                           ": neither a CoMuRoS scenario (needs \"robots\" or \"robot_config\") nor an original robot "
                           "config (needs \"robot_names\")");
  }
  return out;
}

ScenarioCheck check_scenario_file(const fs::path& file) {
  return check_scenario_file(file, home_dir() / "scenarios" / "schema");
}

}  // namespace comuros::evaluation
