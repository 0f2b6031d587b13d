// comuros scenario check's library: native files (the shipped scenario, one
// with inline robots and its own robot types), and errors that name the file
// and the field.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "comuros/evaluation/scenario_check.h"
#include "comuros/scenario/scenario.h"

namespace comuros::evaluation {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class ScenarioCheckTest : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("COMUROS_HOME", COMUROS_SOURCE_DIR, 1);
    dir_ = fs::temp_directory_path() / ("comuros-check-" + std::to_string(::getpid()) + "-" + std::to_string(counter_++));
    fs::create_directories(dir_ / "types");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const json& content) {
    std::ofstream(dir_ / name) << content.dump(1);
    return dir_ / name;
  }
  static json inline_scenario() {
    return {{"name", "tiny"},
            {"type_dirs", {"types"}},
            {"robots", {{"mule", {{"type", "mule_type"}, {"capabilities", "Carries crates on a flat bed."}, {"morphology", "Payload 40 kg"},
                                  {"state", {{"mode", "idle"}}}, {"start", {0, 0, 0}}}},
                        {"waffle", {{"type", "diff_drive_arm"}, {"capabilities", "Arm, camera, differential drive."}}}}},
            {"places", {{"dock", {{"position", {3, 0}}}}}},
            {"task_specific_rules", {"Crates heavier than 10 kg go on the mule."}}};
  }
  static json mule_type() {
    return {{"type", "mule_type"}, {"properties", {{"payload_kg", 40.0}, {"has_carrier", true}}},
            {"primitives", {{{"name", "go_to"}, {"args", {{{"name", "target"}, {"type", "target"}}}}, {"pre", json::array()},
                             {"add", {"at(self, target)"}}, {"del", {"at(self, ?)"}}}}}};
  }
  fs::path dir_;
  static inline int counter_ = 0;
};

TEST_F(ScenarioCheckTest, ShippedScenarioIsValid) {
  const ScenarioCheck check = check_scenario_file(fs::path(COMUROS_SOURCE_DIR) / "scenarios" / "hardware_experiment");
  EXPECT_EQ(check.format, "comuros-scenario");
  EXPECT_TRUE(check.ok()) << (check.problems.empty() ? "" : check.problems.front());
  EXPECT_EQ(check.robots.size(), 3u);
}

TEST_F(ScenarioCheckTest, InlineRobotsWithTheirOwnTypes) {
  write("types/mule_type.json", mule_type());
  const fs::path file = write("scenario.json", inline_scenario());
  const ScenarioCheck check = check_scenario_file(file);
  EXPECT_TRUE(check.ok()) << (check.problems.empty() ? "" : check.problems.front());
  EXPECT_EQ(check.robots, (std::vector<std::string>{"mule", "waffle"}));
  auto loaded = scenario::load(file.string());
  ASSERT_TRUE(loaded) << loaded.error().message;
  const scenario::RobotSpec* mule = loaded->robot("mule");
  ASSERT_NE(mule, nullptr);
  EXPECT_EQ(mule->capabilities, "Carries crates on a flat bed.");
  EXPECT_EQ(mule->initial_state.value("mode", ""), "idle");
  EXPECT_EQ(mule->property("payload_kg", 0.0), 40.0) << "the scenario's own type file";
  EXPECT_EQ(loaded->task_specific_rules, (std::vector<std::string>{"Crates heavier than 10 kg go on the mule."}));
}

TEST_F(ScenarioCheckTest, ErrorsNameFileAndField) {
  write("types/mule_type.json", mule_type());
  json bad = inline_scenario();
  bad["time_scale"] = "fast";
  bad["robts"] = json::object();
  const fs::path file = write("scenario.json", bad);
  const ScenarioCheck check = check_scenario_file(file);
  EXPECT_FALSE(check.ok());
  bool scale = false, typo = false;
  for (const std::string& p : check.problems) {
    EXPECT_EQ(p.rfind(file.string(), 0), 0u) << p;
    scale = scale || p.find("time_scale: expected number") != std::string::npos;
    typo = typo || p.find("\"robts\" is not allowed") != std::string::npos;
  }
  EXPECT_TRUE(scale && typo);
}

TEST_F(ScenarioCheckTest, MissingTypeAndCapabilities) {
  json no_type = inline_scenario();
  const ScenarioCheck missing_type = check_scenario_file(write("scenario.json", no_type));  // types/mule_type.json not written
  ASSERT_FALSE(missing_type.ok());
  EXPECT_NE(missing_type.problems.front().find("scenario.robots.mule.type"), std::string::npos) << missing_type.problems.front();
  write("types/mule_type.json", mule_type());
  json no_caps = inline_scenario();
  no_caps["robots"]["mule"].erase("capabilities");
  const ScenarioCheck missing_caps = check_scenario_file(write("scenario.json", no_caps));
  ASSERT_FALSE(missing_caps.ok());
  EXPECT_NE(missing_caps.problems.front().find("scenario.robots.mule.capabilities: missing"), std::string::npos) << missing_caps.problems.front();
}

TEST_F(ScenarioCheckTest, BadRobotTypeFileAndUnknownFormat) {
  json type = mule_type();
  type["primitives"][0].erase("add");
  write("types/mule_type.json", type);
  const ScenarioCheck check = check_scenario_file(write("scenario.json", inline_scenario()));
  ASSERT_FALSE(check.ok());
  EXPECT_NE(check.problems.front().find("robots.mule.type 'mule_type'"), std::string::npos) << check.problems.front();
  EXPECT_NE(check.problems.front().find("add"), std::string::npos) << check.problems.front();
  const ScenarioCheck other = check_scenario_file(write("other.json", {{"hello", 1}}));
  EXPECT_EQ(other.format, "unknown");
  EXPECT_FALSE(other.ok());
  std::ofstream(dir_ / "broken.json") << "{\"robot_names\": [";
  EXPECT_FALSE(check_scenario_file(dir_ / "broken.json").ok());
}

TEST_F(ScenarioCheckTest, ConfigWithAStrayRobotAndABadField) {
  // A description of a robot not in robot_names is ignored by the loader: a warning.
  const fs::path file = write("robot_config_x.json", {{"robot_names", json::array({"a"})}, {"robot_capabilities", {{"a", "walks"}, {"b", "flies"}}}});
  const ScenarioCheck check = check_scenario_file(file);
  EXPECT_EQ(check.format, "comuros-config");
  EXPECT_TRUE(check.ok());
  ASSERT_FALSE(check.warnings.empty());
  EXPECT_NE(check.warnings.back().find("robot_capabilities.b: not in robot_names"), std::string::npos) << check.warnings.back();
  // A wrong type is a problem naming the file and the field.
  const fs::path bad = write("robot_config_y.json", {{"robot_names", json::array({"a"})}, {"task_specific_rules", "be careful"}});
  const ScenarioCheck wrong = check_scenario_file(bad);
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.problems.front(), bad.string() + ": task_specific_rules: expected array, got a string \"be careful\" (schema robot_config.schema.json)");
}

}  // namespace
}  // namespace comuros::evaluation
