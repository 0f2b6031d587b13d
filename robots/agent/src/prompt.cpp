#include "comuros/agent/prompt.h"

#include "comuros/agent/sandbox.h"
#include "comuros/text.h"

namespace comuros::agent {

using nlohmann::json;

Expected<RobotProfile> make_profile(const scenario::Scenario& scenario, const std::string& robot) {
  const scenario::RobotSpec* spec = scenario.robot(robot);
  if (spec == nullptr) {
    std::vector<std::string> names;
    for (const auto& known : scenario.robots) names.push_back(known.name);
    return make_error(ErrorCode::kNotFound, "robot \"" + robot + "\" is not in scenario " + scenario.name +
                                                " (robots: " + text::join(names, ", ") + ")");
  }
  RobotProfile profile;
  profile.name = spec->name;
  profile.type = spec->type;
  profile.aliases = spec->aliases;
  profile.description = spec->type_definition.value("description", std::string());
  if (!spec->type_definition.contains("primitives")) {
    return make_error(ErrorCode::kInvalidArgument, "robot type " + spec->type + " declares no \"primitives\"");
  }
  profile.primitives_json = spec->type_definition["primitives"];
  auto primitives = parse_primitives(profile.primitives_json);
  if (!primitives) {
    return make_error(ErrorCode::kInvalidArgument, "robot type " + spec->type + ": " + primitives.error().message);
  }
  profile.primitives = std::move(*primitives);
  if (const scenario::TeamSpec* team = scenario.team_of(robot)) {
    auto shared = std::make_shared<RobotProfile>();
    shared->name = team->name;
    shared->type = "formation_team";
    shared->aliases = team->aliases;
    shared->description = team->type_definition.value("description", std::string());
    shared->primitives_json = team->type_definition["primitives"];
    auto team_primitives = parse_primitives(shared->primitives_json);
    if (!team_primitives) return make_error(ErrorCode::kInvalidArgument, "formation_team: " + team_primitives.error().message);
    shared->primitives = std::move(*team_primitives);
    shared->member = robot;
    profile.team = std::move(shared);
  }
  return profile;
}

json world_context(const scenario::Scenario& scenario) {
  json robots = json::array();
  for (const auto& robot : scenario.robots) robots.push_back({{"name", robot.name}, {"aliases", robot.aliases}});
  for (const auto& team : scenario.teams) robots.push_back({{"name", team.name}, {"aliases", team.aliases}});
  return {{"objects", scenario::objects_json(scenario)}, {"places", scenario::places_json(scenario)}, {"robots", robots}};
}

namespace {

std::string names_line(const json& entries) {
  std::vector<std::string> parts;
  if (!entries.is_array()) return "";
  for (const json& entry : entries) {
    std::string part = entry.value("name", std::string());
    if (entry.contains("aliases") && entry["aliases"].is_array() && !entry["aliases"].empty()) {
      std::vector<std::string> aliases;
      for (const json& alias : entry["aliases"]) {
        if (alias.is_string()) aliases.push_back(alias.get<std::string>());
      }
      part += " (also called: " + text::join(aliases, ", ") + ")";
    }
    parts.push_back(part);
  }
  return text::join(parts, "; ");
}

}  // namespace

std::string system_prompt(const RobotProfile& robot, const json& world) {
  std::string prompt = "You write the program for robot \"" + robot.name + "\" (type " + robot.type + ").";
  if (!robot.member.empty()) {
    prompt = "You write the program for the formation team \"" + robot.name + "\"; robot \"" + robot.member +
             "\" runs it as a member, together with the other members (its driver keeps its slot).";
  }
  if (!robot.description.empty()) prompt += " " + robot.description;
  prompt += "\n\nThe program is Lua 5.4 and may call only these robot functions:\n";
  for (const Primitive& primitive : robot.primitives) {
    std::vector<std::string> names;
    for (const PrimitiveArg& arg : primitive.args) names.push_back(arg.name);
    prompt += "- " + primitive.name + "(" + text::join(names, ", ") + "): " + primitive.description;
    for (const PrimitiveArg& arg : primitive.args) {
      prompt += "\n    " + arg.name + ": " + arg.type + (arg.description.empty() ? "" : " - " + arg.description);
    }
    if (!primitive.returns.empty()) prompt += "\n    returns: " + primitive.returns;
    if (!primitive.use_cases.empty()) prompt += "\n    use cases: " + text::join(primitive.use_cases, "; ");
    prompt += "\n";
  }
  prompt +=
      "\nRules:\n"
      "- Use only the functions above and the helpers print, log, assert, error, type, tostring, tonumber, ipairs, "
      "pairs, next, select and the string, table and math tables. No other libraries or functions exist "
      "(no os, io, require, load, pcall, coroutine, debug).\n"
      "- Names of objects, places and robots are strings, e.g. \"green_object\". Points are tables {x, y} in "
      "metres, e.g. {4, 0}.\n"
      "- Each robot function blocks until it is done and returns true (or a table of results). If it fails, "
      "the program is stopped and the task is reported as failed: do not check results or retry.\n"
      "- Use local variables. No endless loops.\n";
  const std::string objects = names_line(world.value("objects", json::array()));
  const std::string places = names_line(world.value("places", json::array()));
  const std::string robots = names_line(world.value("robots", json::array()));
  if (!objects.empty()) prompt += "\nObjects: " + objects;
  if (!places.empty()) prompt += "\nPlaces: " + places;
  if (!robots.empty()) prompt += "\nRobots: " + robots;
  prompt += "\n\nReply with only the Lua program, no explanation.";
  return prompt;
}

json build_messages(const RobotProfile& robot, const json& world, const std::string& task,
                    const std::string& previous_error) {
  std::string user = task;
  if (!previous_error.empty()) {
    user += "\n\nYour previous program was rejected with this error:\n" + previous_error +
            "\nWrite a corrected program.";
  }
  return json::array({{{"role", "system"}, {"content", system_prompt(robot, world)}},
                      {{"role", "user"}, {"content", user}}});
}

json build_context(const RobotProfile& robot, const json& world, const std::string& task,
                   const std::string& previous_error) {
  return {{"robot", {{"name", robot.name}, {"type", robot.type}, {"primitives", robot.primitives_json}}},
          {"task", task},
          {"objects", world.value("objects", json::array())},
          {"places", world.value("places", json::array())},
          {"robots", world.value("robots", json::array())},
          {"previous_error", previous_error}};
}

std::string extract_program(const std::string& content) {
  const std::size_t open = content.find("```");
  if (open == std::string::npos) return text::trim(content);
  std::size_t body = content.find('\n', open);
  if (body == std::string::npos) return "";
  ++body;
  const std::size_t close = content.find("```", body);
  return text::trim(content.substr(body, close == std::string::npos ? std::string::npos : close - body));
}

}  // namespace comuros::agent
