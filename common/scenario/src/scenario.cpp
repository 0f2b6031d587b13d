#include "comuros/scenario/scenario.h"

#include <algorithm>
#include <cmath>

#include "comuros/json_file.h"
#include "comuros/paths.h"
#include "comuros/text.h"

namespace comuros::scenario {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

Error invalid(const std::string& where, const std::string& what) {
  return make_error(ErrorCode::kInvalidArgument, where + ": " + what);
}

// Field readers that report the exact place of a wrong value.
struct Fields {
  const json& node;
  std::string where;

  Expected<std::string> text(const char* key, const std::string& fallback) const {
    if (!node.contains(key) || node[key].is_null()) return fallback;
    if (!node[key].is_string()) return invalid(where + "." + key, "must be a string");
    return node[key].get<std::string>();
  }
  Expected<double> number(const char* key, double fallback) const {
    if (!node.contains(key)) return fallback;
    if (!node[key].is_number()) return invalid(where + "." + key, "must be a number");
    return node[key].get<double>();
  }
  Expected<std::vector<std::string>> strings(const char* key) const {
    std::vector<std::string> out;
    if (!node.contains(key)) return out;
    if (!node[key].is_array()) return invalid(where + "." + key, "must be an array of strings");
    for (const auto& item : node[key]) {
      if (!item.is_string()) return invalid(where + "." + key, "must be an array of strings");
      out.push_back(item.get<std::string>());
    }
    return out;
  }
  Expected<std::optional<Point>> point(const char* key) const {
    if (!node.contains(key) || node[key].is_null()) return std::optional<Point>{};
    const json& value = node[key];
    if (!value.is_array() || value.size() < 2 || !value[0].is_number() || !value[1].is_number()) {
      return invalid(where + "." + key, "must be [x, y] in metres");
    }
    return std::optional<Point>(Point{value[0].get<double>(), value[1].get<double>()});
  }
};

// A list of objects under `key` (missing: empty). json::value() and a range-for
// would take (or throw on) any other type; this names the field instead.
Expected<json> object_list(const json& node, const char* key, const std::string& where) {
  if (!node.contains(key) || node[key].is_null()) return json::array();
  const json& list = node[key];
  if (!list.is_array()) return invalid(where, "must be a list of objects");
  for (const json& item : list) {
    if (!item.is_object()) return invalid(where, "every entry must be an object");
  }
  return list;
}

// Objects keyed by name under `key` (missing: empty), each entry an object.
Expected<json> object_map(const json& node, const char* key, const std::string& where) {
  if (!node.contains(key) || node[key].is_null()) return json::object();
  const json& map = node[key];
  if (!map.is_object()) return invalid(where, "must be an object keyed by name");
  for (const auto& [name, item] : map.items()) {
    if (!item.is_object()) return invalid(where + "." + name, "must be an object");
  }
  return map;
}

#define COMUROS_TRY(var, expr)             \
  auto var##_result = (expr);              \
  if (!var##_result) return var##_result.error(); \
  auto var = std::move(var##_result.value())

// File tests that never throw: a name too long or otherwise unusable is "not
// there" (the throwing overloads would abort the service on a bad spec).
bool directory_exists(const fs::path& path) {
  std::error_code ignored;
  return fs::is_directory(path, ignored);
}
bool file_exists(const fs::path& path) {
  std::error_code ignored;
  return fs::is_regular_file(path, ignored);
}

fs::path resolve_file(const std::string& spec) {
  fs::path path(spec);
  if (directory_exists(path)) return path / "scenario.json";
  if (file_exists(path)) return path;
  if (spec.find('/') == std::string::npos) return home_dir() / "scenarios" / spec / "scenario.json";
  return path;
}

// Robot type files: the scenario's own `type_dirs` (relative to its folder)
// first, so a scenario can bring primitive libraries for robots the shared
// robots/types/ does not have, then <COMUROS_HOME>/robots/types.
Expected<std::vector<fs::path>> type_dirs(const json& root, const fs::path& dir) {
  std::vector<fs::path> out;
  if (!root.contains("type_dirs")) return out;
  if (!root["type_dirs"].is_array()) return invalid("scenario.type_dirs", "must be a list of folders (relative to the scenario)");
  for (const json& item : root["type_dirs"]) {
    if (!item.is_string()) return invalid("scenario.type_dirs", "must be a list of folders (relative to the scenario)");
    const fs::path folder = dir / item.get<std::string>();
    if (!directory_exists(folder)) return invalid("scenario.type_dirs", "'" + folder.string() + "' is not a folder");
    out.push_back(folder);
  }
  return out;
}

// The robots themselves: from the original robot config file (robot_config)
// or written inline (capabilities, morphology, state per robot).
Expected<std::vector<RobotSpec>> robots_of(const json& root, const fs::path& dir) {
  if (root.contains("robot_config")) {
    if (!root["robot_config"].is_string()) return invalid("scenario.robot_config", "must be the file name of an original-format robot config");
    return read_robot_config(dir / root["robot_config"].get<std::string>());
  }
  if (!root.contains("robots") || !root["robots"].is_object() || root["robots"].empty()) {
    return invalid("scenario.robot_config",
                   "missing: name the robot config file (original format), or describe the robots inline in "
                   "scenario.robots (type, capabilities, morphology, state)");
  }
  std::vector<RobotSpec> robots;
  for (const auto& [name, node] : root["robots"].items()) {
    const Fields fields{node, "scenario.robots." + name};
    if (!node.is_object()) return invalid(fields.where, "must be an object (type, capabilities, morphology, state, ...)");
    RobotSpec robot;
    robot.name = name;
    COMUROS_TRY(capabilities, fields.text("capabilities", ""));
    COMUROS_TRY(morphology, fields.text("morphology", ""));
    if (capabilities.empty()) return invalid(fields.where + ".capabilities", "missing: what the robot can do, in words (the planner reads it)");
    robot.capabilities = capabilities;
    robot.morphology = morphology;
    robot.initial_state = node.value("state", json::object());
    if (!robot.initial_state.is_object()) return invalid(fields.where + ".state", "must be an object (e.g. {\"pose_state\": \"standing\"})");
    robots.push_back(std::move(robot));
  }
  return robots;
}

Status read_robots(const json& root, const fs::path& dir, Scenario& out) {
  auto config = robots_of(root, dir);
  if (!config) return config.error();
  COMUROS_TRY(search, type_dirs(root, dir));
  const json robots = root.value("robots", json::object());
  if (!robots.is_object()) return invalid("scenario.robots", "must be an object keyed by robot name");
  for (RobotSpec& robot : *config) {
    const std::string where = "scenario.robots." + robot.name;
    // A robot's name is part of its driver topics' names (comuros/driver/<robot>/...).
    if (!text::topic_safe_name(robot.name)) return invalid(where, "a robot name may hold letters, digits, '_' and '-' only (it names topics)");
    if (!robots.contains(robot.name)) return invalid(where, "missing: every robot of the config needs a type");
    if (!robots[robot.name].is_object()) return invalid(where, "must be an object (type, aliases, start, watch)");
    const Fields fields{robots[robot.name], where};
    COMUROS_TRY(type, fields.text("type", ""));
    if (type.empty()) return invalid(where + ".type", "missing (one of robots/types/*.json)");
    robot.type = type;
    COMUROS_TRY(aliases, fields.strings("aliases"));
    robot.aliases = aliases;
    if (robots[robot.name].contains("start")) {
      const json& start = robots[robot.name]["start"];
      if (!start.is_array() || start.size() != 3) return invalid(where + ".start", "must be [x, y, theta]");
      for (size_t i = 0; i < 3; ++i) {
        if (!start[i].is_number()) return invalid(where + ".start", "must be [x, y, theta]");
        robot.start[i] = start[i].get<double>();
      }
    }
    if (robots[robot.name].contains("watch") && !robots[robot.name]["watch"].is_boolean()) {
      return invalid(where + ".watch", "true or false");
    }
    robot.watch = robots[robot.name].value("watch", false);
    auto definition = load_robot_type(type, search);
    if (!definition) return invalid(where + ".type", definition.error().message);
    robot.type_definition = std::move(*definition);
  }
  for (const auto& [name, unused] : robots.items()) {
    bool known = false;
    for (const RobotSpec& robot : *config) known = known || robot.name == name;
    if (!known) return invalid("scenario.robots." + name, "not in robot_names of the robot config");
  }
  out.robots = std::move(*config);
  return {};
}

// Task-specific and replanning rules: the robot config's (original format)
// and the scenario's own, in that order.
Status read_rules(const json& root, const fs::path& dir, Scenario& out) {
  std::vector<json> sources;
  if (root.contains("robot_config")) {
    auto config = read_json_file(dir / root["robot_config"].get<std::string>());
    if (config) sources.push_back(*config);
  }
  sources.push_back(root);
  for (size_t i = 0; i < sources.size(); ++i) {
    const json& source = sources[i];
    const bool own = i + 1 == sources.size();
    for (const char* key : {"task_specific_rules", "task_replanning_rules"}) {
      std::vector<std::string>& rules =
          std::string(key) == "task_specific_rules" ? out.task_specific_rules : out.task_replanning_rules;
      if (!source.contains(key)) continue;
      if (!source[key].is_array()) {
        if (own) return invalid(std::string("scenario.") + key, "must be a list of strings");
        continue;
      }
      for (const json& rule : source[key]) {
        if (own && !rule.is_string()) return invalid(std::string("scenario.") + key, "must be a list of strings");
        if (rule.is_string() && !rule.get<std::string>().empty()) rules.push_back(rule.get<std::string>());
      }
    }
  }
  return {};
}

// Formation teams: members are robots of the scenario (each in one team at
// most), their start poses are their slots, so the load starts level.
Status read_teams(const json& root, Scenario& out) {
  const json teams = root.value("teams", json::object());
  if (!teams.is_object()) return invalid("scenario.teams", "must be an object keyed by team name");
  for (const auto& [name, node] : teams.items()) {
    const Fields fields{node, "scenario.teams." + name};
    if (!node.is_object()) return invalid(fields.where, "must be an object (leader, members, carries)");
    if (out.robot(name) != nullptr) return invalid(fields.where, "a team cannot have the name of a robot");
    TeamSpec team;
    team.name = name;
    COMUROS_TRY(aliases, fields.strings("aliases"));
    COMUROS_TRY(leader, fields.text("leader", ""));
    COMUROS_TRY(carries, fields.text("carries", ""));
    team.aliases = aliases;
    team.leader = leader;
    team.carries = carries;
    const json members = node.value("members", json::object());
    if (!members.is_object() || members.size() < 2) {
      return invalid(fields.where + ".members", "must map two or more robots to their slot [dx, dy] (metres, formation frame)");
    }
    for (const auto& [robot, offset] : members.items()) {
      const std::string where = fields.where + ".members." + robot;
      const RobotSpec* spec = out.robot(robot);
      if (spec == nullptr) return invalid(where, "unknown robot '" + robot + "'");
      if (const TeamSpec* other = out.team_of(robot)) return invalid(where, robot + " is already in team " + other->name);
      if (!offset.is_array() || offset.size() != 2 || !offset[0].is_number() || !offset[1].is_number()) {
        return invalid(where, "must be the slot [dx, dy] in metres");
      }
      team.members.push_back({robot, Point{offset[0].get<double>(), offset[1].get<double>()}});
    }
    const TeamMember* lead = team.member(leader);
    if (lead == nullptr) return invalid(fields.where + ".leader", "must be one of the members");
    // Start poses must be the slots (within 5 cm) around the centre the leader implies.
    const RobotSpec* leader_spec = out.robot(leader);
    const double c = std::cos(leader_spec->start[2]);
    const double s = std::sin(leader_spec->start[2]);
    const double cx = leader_spec->start[0] - (c * lead->offset[0] - s * lead->offset[1]);
    const double cy = leader_spec->start[1] - (s * lead->offset[0] + c * lead->offset[1]);
    for (const TeamMember& member : team.members) {
      const RobotSpec* spec = out.robot(member.robot);
      const double sx = cx + c * member.offset[0] - s * member.offset[1];
      const double sy = cy + s * member.offset[0] + c * member.offset[1];
      if (std::hypot(spec->start[0] - sx, spec->start[1] - sy) > 0.05) {
        return invalid("scenario.robots." + member.robot + ".start",
                       "not at its slot in " + name + ": expected [" + std::to_string(sx) + ", " + std::to_string(sy) +
                           "] (the leader's start and the slot offsets)");
      }
    }
    auto definition = load_robot_type("formation_team");
    if (!definition) return invalid(fields.where, definition.error().message);
    team.type_definition = std::move(*definition);
    out.teams.push_back(std::move(team));
  }
  return {};
}

Status read_world(const json& root, Scenario& out) {
  if (Status teams = read_teams(root, out); !teams) return teams.error();
  // Bound to locals: iterating items() of a temporary would dangle.
  COMUROS_TRY(objects, object_map(root, "objects", "scenario.objects"));
  COMUROS_TRY(places, object_map(root, "places", "scenario.places"));
  for (const auto& [name, node] : objects.items()) {
    const Fields fields{node, "scenario.objects." + name};
    ObjectSpec object;
    object.name = name;
    COMUROS_TRY(aliases, fields.strings("aliases"));
    COMUROS_TRY(color, fields.text("color", ""));
    COMUROS_TRY(mass, fields.number("mass_kg", 0.0));
    COMUROS_TRY(position, fields.point("position"));
    COMUROS_TRY(on, fields.text("on", "floor"));
    object.aliases = aliases;
    object.color = color;
    object.mass_kg = mass;
    object.position = position;
    object.on = on;
    if (node.contains("container")) {
      const Fields box{node["container"], fields.where + ".container"};
      COMUROS_TRY(size, box.point("size"));
      COMUROS_TRY(height, box.number("height_m", 0.1));
      if (!size || !((*size)[0] > 0.0) || !((*size)[1] > 0.0)) return invalid(box.where + ".size", "must be [x, y] > 0 in metres");
      if (!(height >= 0.0)) return invalid(box.where + ".height_m", "must be >= 0");
      object.container_size_m = size;
      object.container_height_m = height;
    }
    if (node.contains("known") && !node["known"].is_boolean()) return invalid(fields.where + ".known", "true or false");
    object.known = node.value("known", true);
    const bool on_place = places.is_object() && places.contains(on);
    const bool on_object = objects.contains(on) && on != name;
    if ((on == "floor" || on_place) && !position) {
      return invalid(fields.where + ".position", "needed for an object on the floor or on a place");
    }
    if (on != "floor" && !on_place && !on_object && out.robot(on) == nullptr && out.team(on) == nullptr) {
      return invalid(fields.where + ".on", "'" + on + "' is neither floor, a place, a robot, a team nor a container object of this scenario");
    }
    out.objects.push_back(std::move(object));
  }
  for (const ObjectSpec& object : out.objects) {
    const ObjectSpec* under = out.object(object.on);
    if (under != nullptr && !under->container_size_m) {
      return invalid("scenario.objects." + object.name + ".on", "'" + object.on + "' is an object but not a container (give it \"container\": {\"size\": [x, y]})");
    }
    if (under != nullptr && out.object(under->on) != nullptr) {
      return invalid("scenario.objects." + object.name + ".on", "containers inside containers are not supported");
    }
  }
  for (const TeamSpec& team : out.teams) {
    if (team.carries.empty()) continue;
    const ObjectSpec* load = out.object(team.carries);
    if (load == nullptr) return invalid("scenario.teams." + team.name + ".carries", "unknown object '" + team.carries + "'");
    if (load->on != team.name) {
      return invalid("scenario.objects." + team.carries + ".on", "must be '" + team.name + "': the team carries it");
    }
  }
  for (const auto& [name, node] : places.items()) {
    const Fields fields{node, "scenario.places." + name};
    PlaceSpec place;
    place.name = name;
    COMUROS_TRY(aliases, fields.strings("aliases"));
    COMUROS_TRY(position, fields.point("position"));
    if (!position) return invalid(fields.where + ".position", "missing");
    place.aliases = aliases;
    place.position = *position;
    if (node.contains("shape") && node["shape"].is_object()) {
      const Fields shape{node["shape"], fields.where + ".shape"};
      COMUROS_TRY(size, shape.point("size"));
      place.size = size;
    }
    out.places.push_back(std::move(place));
  }
  size_t index = 0;
  COMUROS_TRY(disruptions, object_list(root, "disruptions", "scenario.disruptions"));
  for (const json& node : disruptions) {
    const Fields fields{node, "scenario.disruptions[" + std::to_string(index++) + "]"};
    DisruptionSpec disruption;
    COMUROS_TRY(id, fields.text("id", "disruption-" + std::to_string(index)));
    COMUROS_TRY(object, fields.text("object", ""));
    COMUROS_TRY(action, fields.text("action", "drop"));
    disruption.id = id;
    disruption.object = object;
    disruption.action = action;
    if (out.object(object) == nullptr) return invalid(fields.where + ".object", "unknown object '" + object + "'");
    if (action == "deflect") {
      COMUROS_TRY(offset, fields.point("offset"));
      if (!offset) return invalid(fields.where + ".offset", "missing: [dx, dy] in metres the push lands off its target");
      disruption.offset = *offset;
      out.disruptions.push_back(std::move(disruption));
      continue;
    }
    if (action != "drop") return invalid(fields.where + ".action", "'" + action + "': supported: drop, deflect");
    const json when = node.value("when", json::object());
    const Fields trigger{when, fields.where + ".when"};
    COMUROS_TRY(robot, trigger.text("robot", ""));
    COMUROS_TRY(distance, trigger.number("distance_from_start_m", 0.0));
    COMUROS_TRY(after, trigger.number("after_s", 0.0));
    if (!robot.empty() && out.robot(robot) == nullptr) return invalid(trigger.where + ".robot", "unknown robot");
    if (robot.empty() && after <= 0.0) return invalid(trigger.where, "needs robot + distance_from_start_m or after_s");
    disruption.robot = robot;
    disruption.distance_from_start_m = distance;
    disruption.after_s = after;
    out.disruptions.push_back(std::move(disruption));
  }
  return {};
}

Status read_demo_and_success(const json& root, Scenario& out) {
  if (root.contains("demo") && !root["demo"].is_object()) return invalid("scenario.demo", "must be an object (timeout_s, steps)");
  const json demo = root.value("demo", json::object());
  const Fields demo_fields{demo, "scenario.demo"};
  COMUROS_TRY(timeout, demo_fields.number("timeout_s", 60.0));
  out.demo_timeout_s = timeout;
  size_t index = 0;
  COMUROS_TRY(steps, object_list(demo, "steps", "scenario.demo.steps"));
  for (const json& node : steps) {
    const Fields fields{node, "scenario.demo.steps[" + std::to_string(index++) + "]"};
    DemoStep step;
    COMUROS_TRY(say, fields.text("say", ""));
    COMUROS_TRY(event, fields.text("event", ""));
    COMUROS_TRY(source, fields.text("source", "user"));
    COMUROS_TRY(wait_for, fields.text("wait_for", ""));
    COMUROS_TRY(delay, fields.number("delay_s", 0.0));
    COMUROS_TRY(human, fields.text("human", ""));
    if (static_cast<int>(!say.empty()) + static_cast<int>(!event.empty()) + static_cast<int>(!human.empty()) != 1) {
      return invalid(fields.where, "give exactly one of say (the user's words), event, or human (the person's help)");
    }
    if (!human.empty()) {
      const Fields puts{node.value("puts", json::object()), fields.where + ".puts"};
      COMUROS_TRY(object, puts.text("object", ""));
      COMUROS_TRY(on, puts.text("on", ""));
      if (out.object(object) == nullptr) return invalid(puts.where + ".object", "unknown object '" + object + "'");
      if (on.empty()) return invalid(puts.where + ".on", "missing: where the person puts it (a container, team, robot or place)");
      step.human = human;
      step.puts_object = object;
      step.puts_on = on;
    }
    if (!wait_for.empty() && wait_for != "goal_started" && wait_for != "goal_completed") {
      return invalid(fields.where + ".wait_for", "'" + wait_for + "': use goal_started, goal_completed or omit");
    }
    if (say.empty() && !wait_for.empty()) return invalid(fields.where + ".wait_for", "only a said command has a goal to wait for");
    if (node.contains("after")) {
      const Fields after{node["after"], fields.where + ".after"};
      COMUROS_TRY(robot, after.text("robot", ""));
      COMUROS_TRY(task, after.text("task_contains", ""));
      if (out.robot(robot) == nullptr) return invalid(after.where + ".robot", "unknown robot '" + robot + "'");
      step.after_robot = robot;
      step.after_task = task;
    }
    step.say = say;
    step.event = event;
    step.source = source;
    step.wait_for = wait_for;
    step.delay_s = delay;
    out.demo_steps.push_back(std::move(step));
  }
  index = 0;
  COMUROS_TRY(intents, object_list(root, "intents", "scenario.intents"));
  for (const json& node : intents) {
    const Fields fields{node, "scenario.intents[" + std::to_string(index++) + "]"};
    IntentSpec intent;
    COMUROS_TRY(means, fields.text("means", ""));
    intent.means = means;
    intent.cancels_latest = node.contains("cancels") && node["cancels"] == "latest";
    if (node.contains("cancels") && !intent.cancels_latest) {
      return invalid(fields.where + ".cancels", "use \"latest\" (withdraw the newest unfinished goal) or omit");
    }
    for (const json& phrase : node.value("phrases", json::array())) {
      if (!phrase.is_string() || phrase.get<std::string>().empty()) return invalid(fields.where + ".phrases", "non-empty strings");
      intent.phrases.push_back(phrase.get<std::string>());
    }
    if (intent.phrases.empty()) return invalid(fields.where + ".phrases", "missing: the words that express the intent");
    if (intent.means.empty() && !intent.cancels_latest) {
      return invalid(fields.where + ".means", "missing: the command the intent stands for");
    }
    out.intents.push_back(std::move(intent));
  }
  if (root.contains("humans") && !root["humans"].is_boolean()) return invalid("scenario.humans", "true or false");
  out.humans = root.value("humans", false);
  index = 0;
  for (const json& node : root.value("success", json::array())) {
    const std::string where = "scenario.success[" + std::to_string(index++) + "]";
    if (!node.is_object() || node.size() != 1) return invalid(where, "must be {\"object_on\": {...}}, {\"robot_near\": {...}} or {\"object_near\": {...}}");
    SuccessCheck check;
    check.kind = node.begin().key();
    const Fields fields{node.begin().value(), where + "." + check.kind};
    COMUROS_TRY(object, fields.text("object", ""));
    COMUROS_TRY(robot, fields.text("robot", ""));
    COMUROS_TRY(entity, fields.text("entity", ""));
    COMUROS_TRY(point, fields.point("point"));
    COMUROS_TRY(tolerance, fields.number("tolerance_m", 0.3));
    check.object = object;
    check.robot = robot;
    check.entity = entity;
    check.point = point;
    check.tolerance_m = tolerance;
    if (check.kind != "object_on" && check.kind != "robot_near" && check.kind != "object_near") {
      return invalid(where, "unknown check '" + check.kind + "' (object_on, robot_near, object_near)");
    }
    if (check.kind == "object_near") {  // an object left near an entity or a point
      if (out.object(object) == nullptr) return invalid(fields.where + ".object", "unknown object '" + object + "'");
      if (!point && out.object(entity) == nullptr && out.robot(entity) == nullptr &&
          std::none_of(out.places.begin(), out.places.end(), [&](const PlaceSpec& p) { return p.name == entity; })) {
        return invalid(fields.where + ".entity", "unknown entity '" + entity + "' (or give a point)");
      }
      out.success.push_back(std::move(check));
      continue;
    }
    const bool place_support = check.kind == "object_on" && std::any_of(out.places.begin(), out.places.end(),
                                                                        [&](const PlaceSpec& p) { return p.name == robot; });
    const bool other_support = check.kind == "object_on" && (out.team(robot) != nullptr || out.object(robot) != nullptr);
    if (out.robot(robot) == nullptr && !place_support && !other_support) {
      return invalid(fields.where + ".robot", "unknown robot '" + robot + "'" +
                                                  (check.kind == "object_on" ? " (or place)" : ""));
    }
    out.success.push_back(std::move(check));
  }
  return {};
}

}  // namespace

double RobotSpec::property(const std::string& key, double fallback) const {
  const json properties = type_definition.value("properties", json::object());
  return properties.contains(key) && properties[key].is_number() ? properties[key].get<double>() : fallback;
}

bool RobotSpec::flag(const std::string& key) const {
  const json properties = type_definition.value("properties", json::object());
  return properties.contains(key) && properties[key].is_boolean() && properties[key].get<bool>();
}

std::vector<std::string> Scenario::robot_names() const {
  std::vector<std::string> names;
  for (const RobotSpec& spec : robots) names.push_back(spec.name);
  return names;
}

const RobotSpec* Scenario::robot(const std::string& robot_name) const {
  for (const RobotSpec& spec : robots) {
    if (spec.name == robot_name) return &spec;
  }
  return nullptr;
}

const TeamSpec* Scenario::team(const std::string& team_name) const {
  for (const TeamSpec& spec : teams) {
    if (spec.name == team_name) return &spec;
  }
  return nullptr;
}

const TeamSpec* Scenario::team_of(const std::string& robot_name) const {
  for (const TeamSpec& spec : teams) {
    if (spec.member(robot_name) != nullptr) return &spec;
  }
  return nullptr;
}

const TeamMember* TeamSpec::member(const std::string& robot_name) const {
  for (const TeamMember& m : members) {
    if (m.robot == robot_name) return &m;
  }
  return nullptr;
}

const ObjectSpec* Scenario::object(const std::string& object_name) const {
  for (const ObjectSpec& spec : objects) {
    if (spec.name == object_name) return &spec;
  }
  return nullptr;
}

Expected<std::vector<RobotSpec>> read_robot_config(const fs::path& path) {
  auto root = read_json_file(path);
  if (!root) return root.error();
  const std::string where = path.string();
  if (!root->contains("robot_names") || !(*root)["robot_names"].is_array()) {
    return invalid(where, "robot_names: missing (a list of robot names)");
  }
  std::vector<RobotSpec> robots;
  for (const json& name : (*root)["robot_names"]) {
    if (!name.is_string() || name.get<std::string>().empty()) return invalid(where, "robot_names: names must be strings");
    RobotSpec robot;
    robot.name = name.get<std::string>();
    for (const RobotSpec& existing : robots) {
      if (existing.name == robot.name) return invalid(where, "robot_names: '" + robot.name + "' appears twice");
    }
    const json capabilities = root->value("robot_capabilities", json::object());
    const json morphology = root->value("robot_morphology", json::object());
    const json states = root->value("robot_states", json::object());
    robot.capabilities = capabilities.contains(robot.name) && capabilities[robot.name].is_string()
                             ? capabilities[robot.name].get<std::string>() : "";
    robot.morphology = morphology.contains(robot.name) && morphology[robot.name].is_string()
                           ? morphology[robot.name].get<std::string>() : "";
    robot.initial_state = states.contains(robot.name) ? states[robot.name] : json::object();
    robots.push_back(std::move(robot));
  }
  return robots;
}

Expected<json> load_robot_type(const std::string& type) { return load_robot_type(type, {}); }

Expected<json> load_robot_type(const std::string& type, const std::vector<fs::path>& search_first) {
  fs::path path = home_dir() / "robots" / "types" / (type + ".json");
  for (const fs::path& dir : search_first) {
    if (file_exists(dir / (type + ".json"))) {
      path = dir / (type + ".json");
      break;
    }
  }
  auto definition = read_json_file(path);
  if (!definition) {
    return make_error(ErrorCode::kNotFound, "robot type '" + type + "': " + definition.error().message);
  }
  if (!definition->contains("primitives") || !(*definition)["primitives"].is_array()) {
    return invalid(path.string(), "primitives: missing (a list of primitive declarations)");
  }
  return definition;
}

Expected<Scenario> load(const std::string& full_spec) {
  const size_t hash = full_spec.rfind('#');
  const std::string spec = hash == std::string::npos ? full_spec : full_spec.substr(0, hash);
  const std::string variant = hash == std::string::npos ? "" : full_spec.substr(hash + 1);
  const fs::path file = resolve_file(spec);
  auto root = read_json_file(file);
  if (!root) {
    return make_error(root.error().code, "scenario '" + spec + "': " + root.error().message +
                                             " (give a folder, its scenario.json, or a name under scenarios/)");
  }
  if (!root->is_object()) return invalid(file.string(), "must be a JSON object (name, robots, objects, places, demo, ...)");
  if (hash != std::string::npos) {
    const json variants = root->value("variants", json::object());
    if (variant.empty() || !variants.is_object() || !variants.contains(variant) || !variants[variant].is_object()) {
      std::string known;
      if (variants.is_object())
        for (const auto& [name, ignored] : variants.items()) known += (known.empty() ? "" : ", ") + name;
      return invalid(file.string() + ".variants", "no variant '" + variant + "' (known: " +
                                                      (known.empty() ? "none" : known) + ")");
    }
    root->merge_patch(variants[variant]);
  }
  root->erase("variants");
  Scenario out;
  out.variant = variant;
  out.directory = file.parent_path();
  const Fields top{*root, file.string()};
  COMUROS_TRY(name, top.text("name", out.directory.filename().string()));
  COMUROS_TRY(description, top.text("description", ""));
  COMUROS_TRY(scale, top.number("time_scale", 1.0));
  out.name = name;
  out.description = description;
  out.time_scale = scale;
  if (!(scale > 0.0)) return invalid(file.string() + ".time_scale", "must be > 0");
  // The sections' errors name the field ("scenario.robots.waffle.type: ..."); the file is added here.
  const auto in_file = [&file](const Error& error) {
    return make_error(error.code, file.string() + ": " + error.message);
  };
  if (Status status = read_robots(*root, out.directory, out); !status) return in_file(status.error());
  if (Status status = read_world(*root, out); !status) return in_file(status.error());
  if (Status status = read_demo_and_success(*root, out); !status) return in_file(status.error());
  if (Status status = read_rules(*root, out.directory, out); !status) return in_file(status.error());
  return out;
}

json robots_json(const Scenario& scenario) {
  json robots = json::array();
  for (const RobotSpec& robot : scenario.robots) {
    robots.push_back({{"name", robot.name},
                      {"type", robot.type},
                      {"aliases", robot.aliases},
                      {"capabilities", robot.capabilities},
                      {"morphology", robot.morphology},
                      {"properties", robot.type_definition.value("properties", json::object())},
                      {"primitives", robot.type_definition["primitives"]}});
  }
  return robots;
}

json objects_json(const Scenario& scenario) {
  json objects = json::array();
  for (const ObjectSpec& object : scenario.objects) {
    json position = object.position ? json::array({(*object.position)[0], (*object.position)[1]}) : json(nullptr);
    objects.push_back({{"name", object.name}, {"aliases", object.aliases}, {"color", object.color},
                       {"mass_kg", object.mass_kg}, {"position", position}, {"on", object.on}});
    if (object.container_size_m) {
      objects.back()["container"] = {{"size", {(*object.container_size_m)[0], (*object.container_size_m)[1]}},
                                     {"height_m", object.container_height_m}};
    }
  }
  return objects;
}

json teams_json(const Scenario& scenario) {
  json teams = json::array();
  for (const TeamSpec& team : scenario.teams) {
    json members = json::array();
    json slots = json::object();
    for (const TeamMember& m : team.members) {
      members.push_back(m.robot);
      slots[m.robot] = {m.offset[0], m.offset[1]};
    }
    teams.push_back({{"name", team.name},
                     {"type", "formation_team"},
                     {"aliases", team.aliases},
                     {"members", members},
                     {"leader", team.leader},
                     {"slots", slots},
                     {"carries", team.carries},
                     {"capabilities", team.type_definition.value("description", std::string())},
                     {"properties", team.type_definition.value("properties", json::object())},
                     {"primitives", team.type_definition["primitives"]}});
  }
  return teams;
}

json places_json(const Scenario& scenario) {
  json places = json::array();
  for (const PlaceSpec& place : scenario.places) {
    places.push_back({{"name", place.name}, {"aliases", place.aliases},
                      {"position", json::array({place.position[0], place.position[1]})}});
  }
  return places;
}

}  // namespace comuros::scenario
