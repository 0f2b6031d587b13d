// The world as the request context describes it: robots (with their primitive
// schemas and live state), objects, places, goals, steps and events.
// Why: one validated view of the context for the three entry points; every
// malformed field is reported with its location.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "comuros/expected.h"
#include "comuros/planning/domain.h"
#include "comuros/planning/text.h"

namespace comuros::planning {

using Point = std::pair<double, double>;

struct RobotInfo {
  std::string name;
  std::string type;
  std::vector<std::string> aliases;
  nlohmann::json properties = nlohmann::json::object();
  std::vector<PrimitiveSchema> primitives;
  std::optional<Point> pose;
  double theta = 0.0;  // heading, radians (state.pose[2])
  std::string posture;  // "standing" | "sitting" | "" (unknown: treated as standing)
  std::vector<std::string> carrying;
  std::vector<std::string> holding;
  bool busy = false;
  bool available = true;
  std::string current_step;
  // A formation team (context.teams): acts as one robot, its steps go to all members.
  std::vector<std::string> members;
  std::string leader;

  bool is_team() const { return !members.empty(); }
  double number(const char* key, double fallback) const;
  double approach_distance() const { return number("approach_distance_m", 0.3); }
};

struct ObjectInfo {
  std::string name;
  std::vector<std::string> aliases;
  std::optional<double> mass_kg;
  std::optional<Point> position;
  std::string on;  // "floor" | robot name (its carrier) | "held:<robot>" | place name | ""
  bool observed = false;  // overridden by an event observation
};

struct PlaceInfo {
  std::string name;
  std::vector<std::string> aliases;
  std::optional<Point> position;
};

struct GoalInfo {
  std::string id, text, status;
  std::vector<std::string> assignees;
  // The user was told it cannot be done (or it failed too often): not planned again
  // unless a command asks for it.
  bool given_up = false;
};

struct StepInfo {
  std::string id, goal, task, status;
  std::vector<std::string> assignees;
};

struct EventInfo {
  std::string id, source, text;
  bool has_observation = false;
  std::string obs_object, obs_on;
  std::optional<Point> obs_position;
};

// A phrase the scenario gives a meaning ("i am hungry" -> a command).
struct IntentInfo {
  std::vector<std::string> phrases;
  std::string means;            // "" = only withdraw
  bool cancels_latest = false;  // withdraws the newest unfinished goal
};

struct World {
  std::string command;
  std::vector<IntentInfo> intents;  // context.intents
  bool humans = false;              // context.humans: a person may take steps no robot can do
  std::vector<RobotInfo> robots;
  std::vector<ObjectInfo> objects;
  std::vector<PlaceInfo> places;
  std::vector<GoalInfo> goals;
  std::vector<StepInfo> steps;
  std::vector<EventInfo> events;
  std::size_t node_limit = 20000;  // context.planner.node_limit

  const RobotInfo* robot(const std::string& name) const;
  const ObjectInfo* object(const std::string& name) const;
  const PlaceInfo* place(const std::string& name) const;
  const StepInfo* step(const std::string& id) const;
  // Position of an entity or point constant (objects on a carrier or held: the robot's pose).
  std::optional<Point> position_of(const std::string& name) const;
  Lexicon lexicon() const;
};

// Readers for the parts of a context. `need_primitives`: robots must declare primitives.
Expected<RobotInfo> load_robot(const nlohmann::json& j, const std::string& where, bool need_primitives);
Expected<World> load_world(const nlohmann::json& context, bool need_primitives);

// Applies event observations to objects (the newest observation of an object wins).
void apply_observations(World& world);

// Goals whose status is not final (COMPLETED, CANCELLED, SUPERSEDED are final).
bool is_active_status(const std::string& status);

}  // namespace comuros::planning
