#include "comuros/bench/team_scenario.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

namespace comuros::bench {

using nlohmann::json;

namespace {

struct TypeText {
  const char* type;
  const char* capabilities;
  const char* morphology;
};

// The wording of scenarios/benchmark's robots of the same types.
constexpr TypeText kTypes[] = {
    {"diff_drive", "Differential-drive robot (TurtleBot3 Burger class) with a camera: drives on flat floors and finds objects.",
     "Speed 0-0.2 m/s, 138 x 178 x 192 mm, no arm"},
    {"diff_drive_arm",
     "Differential-drive robot (TurtleBot3 Waffle class) with a short arm and a camera: drives on flat floors, finds "
     "objects, picks light objects (up to 0.5 kg) from the floor and places them on a place or on a sitting quadruped's "
     "carrier.",
     "Payload ~0.5 kg, arm reach ~0.4 m, max height 0.3 m, speed 0-0.5 m/s, 300 x 300 x 120 mm"},
    {"quadruped", "Quadruped robot with a carrier on its back: walks, sits and stands, carries objects placed on its back.",
     "Payload ~5 kg, carrier 0.45 m high standing and 0.25 m sitting, speed 0-1.0 m/s"},
};

}  // namespace

std::string team_robot_name(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "bot_%03d", index);
  return name;
}

Expected<std::filesystem::path> write_team_scenario(const std::filesystem::path& dir, const TeamSpec& spec) {
  if (spec.robots < 1) return make_error(ErrorCode::kInvalidArgument, "a team needs at least one robot");
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) return make_error(ErrorCode::kFailed, "cannot create " + dir.string() + ": " + error.message());
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(spec.robots))));
  json robots = json::object();
  for (int i = 0; i < spec.robots; ++i) {
    const TypeText& type = spec.types == "mixed" ? kTypes[i % 3] : kTypes[0];
    json state = {{"battery_state", "full"}, {"mode", "idle"}};
    if (std::string(type.type) == "quadruped") state["pose_state"] = "standing";
    robots[team_robot_name(i + 1)] = {{"type", type.type},
                                      {"aliases", json::array()},
                                      {"capabilities", type.capabilities},
                                      {"morphology", type.morphology},
                                      {"state", state},
                                      {"start", {static_cast<double>(i % columns), static_cast<double>(i / columns), 0.0}}};
  }
  const double far = static_cast<double>(columns) + 2.0;
  const json scenario = {
      {"name", "team_" + std::to_string(spec.robots)},
      {"description", "Generated team of " + std::to_string(spec.robots) + " robots for the benchmarks."},
      {"time_scale", 1.0},
      {"robots", robots},
      {"objects", {{"crate", {{"aliases", {"crate", "box"}}, {"mass_kg", 0.3}, {"position", {far, 0.0}}}}}},
      {"places", {{"dock_1", {{"aliases", {"dock 1"}}, {"position", {far, 1.0}}}},
                  {"dock_2", {{"aliases", {"dock 2"}}, {"position", {far, 3.0}}}}}}};
  std::ofstream out(dir / "scenario.json");
  out << scenario.dump(1) << "\n";
  if (!out) return make_error(ErrorCode::kFailed, "cannot write " + (dir / "scenario.json").string());
  return dir;
}

}  // namespace comuros::bench
