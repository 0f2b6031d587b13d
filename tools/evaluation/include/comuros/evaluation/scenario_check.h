// `comuros scenario check FILE`: is a scenario file usable, and if not, what
// exactly is wrong (file, field, how to fix)? Two formats are recognised:
//   comuros-scenario  a native scenarios/<name>/scenario.json (or its folder),
//                     validated against scenarios/schema/scenario.schema.json
//                     and then loaded (robot types exist and match
//                     robot_type.schema.json, names refer to known robots,
//                     objects and places);
//   comuros-config    an original implementation's robot_config_*.json, read
//                     unchanged (robot_config.schema.json, then the loader).
// Gaps the original files have and the loader tolerates (a robot without
// morphology or state) are warnings, not problems.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace comuros::evaluation {

struct ScenarioCheck {
  std::string file;                   // the file that was checked
  std::string format;                 // comuros-scenario | comuros-config | unknown
  std::vector<std::string> robots;    // exact robot names, when they could be read
  std::vector<std::string> problems;  // "FILE: field: what is wrong (how to fix)"; empty = usable
  std::vector<std::string> warnings;
  bool ok() const { return problems.empty(); }
  nlohmann::json to_json() const;     // {file, format, robots, problems, warnings}
};

// `schema_dir` holds scenario.schema.json, robot_config.schema.json and
// robot_type.schema.json (<COMUROS_HOME>/scenarios/schema by default).
ScenarioCheck check_scenario_file(const std::filesystem::path& file, const std::filesystem::path& schema_dir);
ScenarioCheck check_scenario_file(const std::filesystem::path& file);

}  // namespace comuros::evaluation
