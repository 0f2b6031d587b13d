// Ground-truth files and datasets: what is accepted, and errors that say
// which file and field is wrong.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "comuros/evaluation/dataset.h"

namespace comuros::evaluation {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kHardware = fs::path(COMUROS_SOURCE_DIR) / "scenarios" / "hardware_experiment";

json go_task() {
  return {{"id", "t1"}, {"command", "waffle go to the bottle"}, {"classification", {"independent"}}, {"why", "waffle is named"},
          {"plans", {{{"steps", {{{"id", "go"}, {"assignees", {"waffle"}}, {"match", {"go|drive", "bottle"}}}}}}}}};
}

class DatasetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("COMUROS_HOME", COMUROS_SOURCE_DIR, 1);
    dir_ = fs::temp_directory_path() / ("comuros-dataset-" + std::to_string(::getpid()) + "-" + std::to_string(counter_++));
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path tasks(const std::string& set, const std::string& scenario, const std::vector<json>& tasks_list) {
    fs::create_directories(dir_ / set / scenario);
    const fs::path file = dir_ / set / scenario / "tasks.json";
    std::ofstream(file) << json{{"scenario", kHardware.string()}, {"tasks", json(tasks_list)}}.dump(1);
    return file;
  }
  std::string error(const std::string& set = "main") {
    auto loaded = load_dataset(dir_, set);
    return loaded ? std::string() : loaded.error().message;
  }
  fs::path dir_;
  static inline int counter_ = 0;
};

TEST_F(DatasetTest, LoadsScenariosAndTasks) {
  tasks("main", "b", {go_task()});
  tasks("main", "a", {go_task(), {{"id", "t2"}, {"command", "burger pick the bottle"}, {"classification", {"infeasible"}}, {"why", "no arm"}}});
  auto loaded = load_dataset(dir_, "main");
  ASSERT_TRUE(loaded) << loaded.error().message;
  ASSERT_EQ(loaded->scenarios.size(), 2u);
  EXPECT_EQ(loaded->scenarios[0].name, "a");
  EXPECT_EQ(loaded->scenarios[0].tasks.size(), 2u);
  EXPECT_TRUE(loaded->scenarios[0].tasks[1].infeasible());
  EXPECT_EQ(loaded->scenarios[0].scenario.robots.size(), 3u);
  const TruthStep& go = loaded->scenarios[1].tasks[0].plans[0].steps[0];
  EXPECT_EQ(go.slots, (std::vector<std::vector<std::string>>{{"waffle"}}));
  EXPECT_EQ(go.match, (std::vector<std::vector<std::string>>{{"go", "drive"}, {"bottle"}}));
}

TEST_F(DatasetTest, ErrorsNameFileAndField) {
  EXPECT_NE(error().find("no such folder"), std::string::npos);
  json bad = go_task();
  bad["plans"][0]["steps"][0]["assignees"] = {"dog"};
  const fs::path file = tasks("main", "x", {bad});
  EXPECT_EQ(error(), file.string() + ": tasks[0].plans[0].steps[0].assignees: 'dog' is not a robot of the scenario "
                                     "(robots: robot_dog, waffle, burger, or human)");
  bad = go_task();
  bad["plans"][0]["steps"][0]["after"] = {"later"};
  tasks("main", "x", {bad});
  EXPECT_NE(error().find("tasks[0].plans[0].steps[0].after: 'later' is not an earlier step"), std::string::npos) << error();
  bad = go_task();
  bad.erase("why");
  tasks("main", "x", {bad});
  EXPECT_NE(error().find("tasks[0].why: missing"), std::string::npos) << error();
  bad = go_task();
  bad["classification"] = {"infeasible"};
  tasks("main", "x", {bad});
  EXPECT_NE(error().find("tasks[0].plans: an infeasible task has no plans"), std::string::npos) << error();
  bad = go_task();
  bad["classification"] = {"parallel"};
  tasks("main", "x", {bad});
  EXPECT_NE(error().find("'parallel': use independent"), std::string::npos) << error();
  tasks("main", "x", {go_task(), go_task()});
  EXPECT_NE(error().find("tasks[1].id: 't1' appears twice"), std::string::npos) << error();
  bad = go_task();
  bad["plans"][0]["steps"][0]["kind"] = "human";
  tasks("main", "x", {bad});
  EXPECT_NE(error().find("a human step (kind human) has exactly the assignee 'human'"), std::string::npos) << error();
}

TEST_F(DatasetTest, SetRules) {
  tasks("replanning", "x", {go_task()});
  EXPECT_NE(error("replanning").find("tasks[0].event: missing"), std::string::npos) << error("replanning");
  json replan = go_task();
  replan["event"] = "the bottle fell";
  tasks("main", "x", {replan});
  EXPECT_NE(error().find("tasks[0].setup: missing"), std::string::npos) << error();
  tasks("phrasing", "x", {go_task()});
  EXPECT_NE(error("phrasing").find("tasks[0].phrasings"), std::string::npos) << error("phrasing");
  EXPECT_NE(error("all").find("use main, replanning or phrasing"), std::string::npos);
  fs::remove_all(dir_ / "main" / "x");
  fs::create_directories(dir_ / "main" / "y");
  std::ofstream(dir_ / "main" / "y" / "tasks.json") << json{{"tasks", json::array({go_task()})}}.dump();
  EXPECT_NE(error().find("scenario"), std::string::npos) << "y has no scenario.json: " << error();
}

}  // namespace
}  // namespace comuros::evaluation
