// Generated scenarios with a team of any size, for the prompt and scale
// benchmarks: robots cycle through a mixed set of types (diff-drive,
// diff-drive with arm, quadruped), start on a 1 m grid, and a few places and
// objects exist so that commands like "bot_007 go to dock_1" plan.
#pragma once

#include <filesystem>
#include <string>

#include "comuros/expected.h"

namespace comuros::bench {

struct TeamSpec {
  int robots = 10;
  // "mixed" cycles diff_drive, diff_drive_arm, quadruped; "diff_drive" uses only that type.
  std::string types = "mixed";
};

// "bot_001", "bot_002", ...: names sort like their numbers.
std::string team_robot_name(int index);

// Writes DIR/scenario.json (DIR is created) and returns DIR.
Expected<std::filesystem::path> write_team_scenario(const std::filesystem::path& dir, const TeamSpec& spec);

}  // namespace comuros::bench
