// A scenario: robots (names, types, capabilities from the original robot
// config format), the world (objects, places, disruptions), the demo script
// and the success checks. Loaded from scenarios/<name>/scenario.json.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "comuros/expected.h"

namespace comuros::scenario {

using Point = std::array<double, 2>;

struct RobotSpec {
  std::string name;
  std::string type;                  // robots/types/<type>.json
  std::vector<std::string> aliases;
  std::string capabilities;          // free text from the robot config
  std::string morphology;            // free text from the robot config
  nlohmann::json initial_state;      // robot_states entry of the robot config
  std::array<double, 3> start{0.0, 0.0, 0.0};  // x, y, theta
  bool watch = false;                // reports what its camera sees as events
  nlohmann::json type_definition;    // the type file: description, properties, primitives

  double property(const std::string& key, double fallback) const;
  bool flag(const std::string& key) const;
};

struct ObjectSpec {
  std::string name;
  std::vector<std::string> aliases;
  std::string color;
  double mass_kg = 0.0;
  std::optional<Point> position;     // when on the floor
  std::string on = "floor";          // floor | robot (its carrier) | place | team | container object
  // An open box other objects can fall into (footprint in metres, x by y); nullopt: not a container.
  std::optional<Point> container_size_m;
  double container_height_m = 0.0;
  // false: in the world, but the team does not know of it until a robot's
  // camera finds it (survivors to be searched for).
  bool known = true;
};

// A formation team: robots that move together holding a shared load (the
// paper's three TurtleBots carrying a box). Offsets are each member's slot in
// the formation frame (x ahead, y left) relative to the formation centre, where
// the carried load rests; the frame's heading is the leader's.
struct TeamMember {
  std::string robot;
  Point offset{0.0, 0.0};
};
struct TeamSpec {
  std::string name;
  std::vector<std::string> aliases;
  std::string leader;
  std::vector<TeamMember> members;   // the leader included
  std::string carries;               // object resting on the team, or ""
  nlohmann::json type_definition;    // robots/types/formation_team.json (the team's primitives)
  const TeamMember* member(const std::string& robot) const;
};

struct PlaceSpec {
  std::string name;
  std::vector<std::string> aliases;
  Point position{0.0, 0.0};
  std::optional<Point> size;         // shape.size [x, y] in metres (areas, tables, containers)
};

struct DisruptionSpec {
  std::string id;
  std::string object;
  std::string action;                // drop | deflect (the next push of `object` lands `offset` off its target)
  Point offset{0.0, 0.0};            // deflect
  std::string robot;                 // trigger: this robot ...
  double distance_from_start_m = 0.0;  // ... has moved this far from its start
  double after_s = 0.0;              // or: simulated time since start (0 = unused)
};

// One scripted user action of a demo: say a command, or report an event.
struct DemoStep {
  std::string say;
  std::string event;                 // instead of `say`: a raw event text ...
  // ... or the person's help: once a human step waits, the simulated person
  // puts `puts_object` on/into `puts_on` in the world and reports done saying this.
  std::string human;
  std::string puts_object;
  std::string puts_on;
  std::string source = "user";       // ... and who reports it
  std::string wait_for;              // goal_started | goal_completed | "" (no wait)
  double delay_s = 0.0;
  // Act only once `after_robot` is running a step whose task contains `after_task`
  // (an interruption "mid-way").
  std::string after_robot;
  std::string after_task;
};

// A phrase the task manager should read as a known intent ("I am hungry"):
// what it means as a command, and whether it withdraws the newest unfinished goal.
struct IntentSpec {
  std::vector<std::string> phrases;  // lower case, compared without punctuation
  std::string means;                 // a command the planner understands
  bool cancels_latest = false;
};

struct SuccessCheck {
  std::string kind;                  // object_on | robot_near | object_near
  std::string object;
  std::string robot;
  std::string entity;
  std::optional<Point> point;
  double tolerance_m = 0.3;
};

struct Scenario {
  std::string name;
  std::string description;
  std::filesystem::path directory;
  double time_scale = 1.0;
  std::vector<RobotSpec> robots;
  std::vector<ObjectSpec> objects;
  std::vector<PlaceSpec> places;
  std::vector<TeamSpec> teams;
  std::vector<DisruptionSpec> disruptions;
  std::vector<DemoStep> demo_steps;
  double demo_timeout_s = 60.0;
  std::vector<SuccessCheck> success;
  std::vector<std::string> task_specific_rules;
  std::vector<std::string> task_replanning_rules;
  std::vector<IntentSpec> intents;
  bool humans = false;               // a person can take steps no robot can do
  std::string variant;               // "" or the name of the applied variant

  std::vector<std::string> robot_names() const;           // in the config's order
  const RobotSpec* robot(const std::string& name) const;  // exact name only
  const ObjectSpec* object(const std::string& name) const;
  const TeamSpec* team(const std::string& name) const;
  const TeamSpec* team_of(const std::string& robot) const;  // the team the robot belongs to, or nullptr
};

// `spec` is a scenario folder, its scenario.json, or a bare name under
// <COMUROS_HOME>/scenarios/, optionally followed by "#VARIANT": the variant's
// object in "variants" is merged over the file (JSON merge patch) first, so
// every service given the same spec sees the same variant. Errors name the
// file and the field.
// Robots come from the original robot config (`robot_config`) or are written
// inline (`robots.<name>.capabilities/morphology/state`); rules from both the
// config and the scenario (`task_specific_rules`, `task_replanning_rules`);
// robot types from the scenario's `type_dirs`, then robots/types/.
Expected<Scenario> load(const std::string& spec);

// Reads an original-format robot config (robot_config_*.json) into robot
// specs without types; used by load() and by tools reading those files as-is.
Expected<std::vector<RobotSpec>> read_robot_config(const std::filesystem::path& path);

// Loads robots/types/<type>.json from COMUROS_HOME.
Expected<nlohmann::json> load_robot_type(const std::string& type);
// The same, looking in `search_first` (a scenario's type_dirs) before.
Expected<nlohmann::json> load_robot_type(const std::string& type, const std::vector<std::filesystem::path>& search_first);

// The scenario as the planner's context expects it: robots (with properties
// and primitives), objects, places. Live state is added by the caller.
nlohmann::json robots_json(const Scenario& scenario);
nlohmann::json objects_json(const Scenario& scenario);
nlohmann::json places_json(const Scenario& scenario);
// Teams as robot-like entries for the planner: name, type formation_team,
// members, leader, properties and primitives of the team type.
nlohmann::json teams_json(const Scenario& scenario);

}  // namespace comuros::scenario
