#include <gtest/gtest.h>

#include <vector>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>

#include <unistd.h>

#include "comuros/scenario/scenario.h"

namespace comuros::scenario {
namespace {

namespace fs = std::filesystem;

class ScenarioTest : public ::testing::Test {
 protected:
  void SetUp() override { setenv("COMUROS_HOME", COMUROS_SOURCE_DIR, 1); }
  void TearDown() override {
    std::error_code ignored;
    for (const fs::path& dir : scratch_) fs::remove_all(dir, ignored);
  }

  // A scratch copy of hardware_experiment with `edit` applied to scenario.json.
  fs::path variant(const std::function<void(nlohmann::json&)>& edit) {
    const fs::path dir = fs::temp_directory_path() / ("comuros-scenario-" + std::to_string(::getpid()) + "-" +
                                                      std::to_string(counter_++));
    fs::create_directories(dir);
    scratch_.push_back(dir);
    const fs::path source = fs::path(COMUROS_SOURCE_DIR) / "scenarios" / "hardware_experiment";
    fs::copy_file(source / "robot_config.json", dir / "robot_config.json", fs::copy_options::overwrite_existing);
    std::ifstream in(source / "scenario.json");
    nlohmann::json root = nlohmann::json::parse(in);
    edit(root);
    std::ofstream(dir / "scenario.json") << root.dump(2);
    return dir;
  }
  int counter_ = 0;
  std::vector<fs::path> scratch_;  // removed after each test
};

TEST_F(ScenarioTest, LoadsByNameFolderOrFile) {
  const fs::path folder = fs::path(COMUROS_SOURCE_DIR) / "scenarios" / "hardware_experiment";
  for (const std::string& spec : std::vector<std::string>{"hardware_experiment", folder.string(), (folder / "scenario.json").string()}) {
    auto loaded = load(spec);
    ASSERT_TRUE(loaded) << spec << ": " << loaded.error().message;
    EXPECT_EQ(loaded->name, "hardware_experiment");
  }
}

TEST_F(ScenarioTest, HardwareExperimentHasTheRobotsOfTheOriginalConfig) {
  auto loaded = load("hardware_experiment");
  ASSERT_TRUE(loaded) << loaded.error().message;
  ASSERT_EQ(loaded->robots.size(), 3u);
  const RobotSpec* dog = loaded->robot("robot_dog");
  ASSERT_NE(dog, nullptr);
  EXPECT_EQ(dog->type, "quadruped");
  EXPECT_NE(dog->capabilities.find("carrier on its back"), std::string::npos);
  EXPECT_TRUE(dog->flag("has_carrier"));
  EXPECT_EQ(loaded->robot("robot"), nullptr) << "exact names only";
  ASSERT_NE(loaded->object("green_object"), nullptr);
  EXPECT_EQ(loaded->object("green_object")->on, "robot_dog");
  ASSERT_EQ(loaded->disruptions.size(), 1u);
  EXPECT_EQ(loaded->demo_steps.size(), 2u);
  EXPECT_EQ(robots_json(*loaded).size(), 3u);
}

TEST_F(ScenarioTest, AVariantIsMergedOverTheFile) {
  auto base = load("hardware_experiment");
  auto quiet = load("hardware_experiment#irrelevant-event");
  ASSERT_TRUE(base) << base.error().message;
  ASSERT_TRUE(quiet) << quiet.error().message;
  EXPECT_EQ(quiet->variant, "irrelevant-event");
  EXPECT_FALSE(base->disruptions.empty());
  EXPECT_TRUE(quiet->disruptions.empty());
  ASSERT_EQ(quiet->demo_steps.size(), 2u);
  EXPECT_EQ(quiet->demo_steps[1].event, "It stopped raining outside");
  EXPECT_EQ(quiet->robots.size(), base->robots.size());
  auto unknown = load("hardware_experiment#sunny");
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().message.find("no variant 'sunny' (known: irrelevant-event)"), std::string::npos)
      << unknown.error().message;
}

TEST_F(ScenarioTest, UnknownNameSaysWhereItLooked) {
  auto loaded = load("no_such_scenario");
  ASSERT_FALSE(loaded);
  EXPECT_NE(loaded.error().message.find("no_such_scenario"), std::string::npos);
  EXPECT_NE(loaded.error().message.find("name under scenarios/"), std::string::npos);
}

TEST_F(ScenarioTest, ErrorsNameTheField) {
  struct Case {
    std::function<void(nlohmann::json&)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](auto& j) { j["robots"].erase("burger"); }, "scenario.robots.burger: missing"},
      {[](auto& j) { j["robots"]["waffle"]["type"] = "hovercraft"; }, "scenario.robots.waffle.type"},
      {[](auto& j) { j["objects"]["bottle"].erase("position"); }, "scenario.objects.bottle.position"},
      {[](auto& j) { j["objects"]["green_object"]["on"] = "robot"; }, "'robot' is neither floor, a place, a robot, a team nor a container object"},
      {[](auto& j) { j["intents"] = nlohmann::json::array({{{"means", "go home"}}}); }, "scenario.intents[0].phrases: missing"},
      {[](auto& j) { j["intents"] = nlohmann::json::array({{{"phrases", {"hi"}}, {"means", "x"}, {"cancels", "all"}}}); },
       "scenario.intents[0].cancels"},
      {[](auto& j) { j["demo"]["steps"] = nlohmann::json::array({{{"say", "a"}, {"event", "b"}}}); }, "give exactly one of say"},
      {[](auto& j) { j["disruptions"][0]["object"] = "cup"; }, "scenario.disruptions[0].object"},
      {[](auto& j) { j["demo"]["steps"][0]["wait_for"] = "soon"; }, "scenario.demo.steps[0].wait_for"},
      {[](auto& j) { j["robots"]["drone"] = {{"type", "diff_drive"}}; }, "scenario.robots.drone: not in robot_names"},
      {[](auto& j) { j["time_scale"] = "fast"; }, "time_scale: must be a number"},
  };
  for (const Case& c : cases) {
    auto loaded = load(variant(c.edit).string());
    ASSERT_FALSE(loaded) << c.expected;
    EXPECT_NE(loaded.error().message.find(c.expected), std::string::npos) << loaded.error().message;
  }
}

}  // namespace
}  // namespace comuros::scenario
