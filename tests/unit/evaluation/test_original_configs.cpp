// Every robot_config_*.json published with the original implementation
// (../shared/reference/comuros-configs) loads unchanged: comuros scenario
// check names its format comuros-config, lists its robots and finds no problem.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "comuros/evaluation/scenario_check.h"
#include "comuros/scenario/scenario.h"

namespace comuros::evaluation {
namespace {

namespace fs = std::filesystem;

const fs::path kConfigs = fs::path(COMUROS_SOURCE_DIR) / ".." / "shared" / "reference" / "comuros-configs";

TEST(OriginalConfigs, AllLoadUnchanged) {
  setenv("COMUROS_HOME", COMUROS_SOURCE_DIR, 1);
  ASSERT_TRUE(fs::is_directory(kConfigs)) << kConfigs;
  size_t count = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(kConfigs)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("robot_config_", 0) != 0 || entry.path().extension() != ".json") continue;
    ++count;
    const ScenarioCheck check = check_scenario_file(entry.path());
    EXPECT_EQ(check.format, "comuros-config") << name;
    EXPECT_TRUE(check.ok()) << name << ": " << (check.problems.empty() ? "" : check.problems.front());
    std::ifstream in(entry.path());
    const nlohmann::json root = nlohmann::json::parse(in);
    EXPECT_EQ(check.robots, root["robot_names"].get<std::vector<std::string>>()) << name;
    auto robots = scenario::read_robot_config(entry.path());
    ASSERT_TRUE(robots) << name << ": " << robots.error().message;
    for (const scenario::RobotSpec& robot : *robots) {
      EXPECT_EQ(robot.capabilities, root["robot_capabilities"].value(robot.name, std::string())) << name << " " << robot.name;
    }
  }
  EXPECT_EQ(count, 58u);
}

TEST(OriginalConfigs, GapsOfTheOriginalFilesAreWarnings) {
  setenv("COMUROS_HOME", COMUROS_SOURCE_DIR, 1);
  // The original home config has no morphology for its two arms.
  const ScenarioCheck check = check_scenario_file(kConfigs / "robot_config_home.json");
  EXPECT_TRUE(check.ok());
  bool named = false;
  for (const std::string& warning : check.warnings) named = named || warning.find("robot_morphology.ur5_chef: missing") != std::string::npos;
  EXPECT_TRUE(named);
}

}  // namespace
}  // namespace comuros::evaluation
