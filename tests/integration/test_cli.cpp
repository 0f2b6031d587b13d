// The scriptable CLI against a running system: up, say, wait, tasks, robots, event.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "comuros/ids.h"
#include "comuros/process/process_group.h"
#include "comuros/testing/isolation.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    isolation_ = testing::make_isolation();
    work_ = fs::temp_directory_path() / ("comuros-cli-" + std::to_string(getpid()));
    fs::create_directories(work_);
    group_ = std::make_unique<process::ProcessGroup>(work_ / "logs");
    auto up = group_->start({"up", bin("comuros"), {"up", "--logs", (work_ / "logs" / "system").string()}, env()});
    ASSERT_TRUE(up) << up.error().message;
    // `up` prints its ready line once every service announced itself.
    ASSERT_TRUE(testing::eventually([&] { return read(up->log).find("ready on") != std::string::npos; }, 60s))
        << read(up->log);
  }
  void TearDown() override {
    group_->stop();
    std::error_code ignored;
    fs::remove_all(work_, ignored);
  }

  static fs::path bin(const std::string& name) { return fs::path(COMUROS_BIN_DIR) / name; }
  std::map<std::string, std::string> env() const {
    return {{"COMUROS_DOMAIN", std::to_string(isolation_.domain_id)},
            {"COMUROS_PARTITION", isolation_.partition},
            {"COMUROS_HOME", COMUROS_SOURCE_DIR}};
  }
  static std::string read(const fs::path& file) {
    std::ifstream in(file);
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
  }
  // Runs `comuros ARGS...` to completion; returns exit code and output.
  std::pair<int, std::string> run(const std::vector<std::string>& args) {
    process::ProcessGroup one(work_ / "logs");
    auto child = one.start({"cli-" + unique_id(args.front()), bin("comuros"), args, env()});
    if (!child) return {-1, child.error().message};
    int status = -1;
    testing::eventually([&] {
      const auto exited = one.reap();
      if (!exited.empty()) status = exited.front().second;
      return !exited.empty();
    }, 90s);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read(child->log)};
  }

  testing::Isolation isolation_;
  fs::path work_;
  std::unique_ptr<process::ProcessGroup> group_;
};

TEST_F(CliTest, AScriptSaysWaitsAndReadsTheMission) {
  auto said = run({"say", "waffle go to the bottle"});
  ASSERT_EQ(said.first, 0) << said.second;
  EXPECT_NE(said.second.find("waffle: go to bottle"), std::string::npos) << said.second;
  auto waited = run({"wait", "--until", "all-completed", "--timeout", "60"});
  ASSERT_EQ(waited.first, 0) << waited.second;
  auto tasks = run({"tasks", "--json"});
  ASSERT_EQ(tasks.first, 0) << tasks.second;
  const auto mission = nlohmann::json::parse(tasks.second);
  ASSERT_EQ(mission["goals"].size(), 1u);
  EXPECT_EQ(mission["goals"][0]["status"], "COMPLETED");
  EXPECT_EQ(mission["tasks"][0]["assignees"][0], "waffle");
  auto robots = run({"robots", "--json"});
  ASSERT_EQ(robots.first, 0) << robots.second;
  EXPECT_EQ(nlohmann::json::parse(robots.second).size(), 3u);
}

TEST_F(CliTest, InfeasibleGoalsAndIrrelevantEventsAreAnswered) {
  auto infeasible = run({"say", "burger pick the bottle"});
  ASSERT_EQ(infeasible.first, 0) << infeasible.second;
  EXPECT_NE(infeasible.second.find("no arm"), std::string::npos) << infeasible.second;
  auto waited = run({"wait", "--until", "all-completed", "--timeout", "20"});
  EXPECT_EQ(waited.first, 1) << "an infeasible goal is not completed: " << waited.second;
  auto event = run({"event", "--source", "window", "it stopped raining"});
  ASSERT_EQ(event.first, 0) << event.second;
  EXPECT_EQ(event.second.rfind("irrelevant", 0), 0u) << event.second;
}

TEST_F(CliTest, BadInputIsAClearUsageError) {
  auto no_text = run({"say"});
  EXPECT_EQ(no_text.first, 2);
  EXPECT_NE(no_text.second.find("usage: comuros say"), std::string::npos);
  auto bad_until = run({"wait", "--until", "soon"});
  EXPECT_EQ(bad_until.first, 2);
  EXPECT_NE(bad_until.second.find("task=ID:STATUS"), std::string::npos);
  auto unknown = run({"fly"});
  EXPECT_EQ(unknown.first, 2);
  EXPECT_NE(unknown.second.find("unknown command 'fly'"), std::string::npos);
}

}  // namespace
}  // namespace comuros

namespace comuros {
namespace {

// The Cyclone DDS monitor sees the Fast DDS services and decodes their samples.
TEST_F(CliTest, TopicMonitorOnCycloneSeesTheFastDdsSystem) {
  auto listed = run({"topic", "list", "--json"});
  ASSERT_EQ(listed.first, 0) << listed.second;
  std::map<std::string, nlohmann::json> topics;
  for (const auto& row : nlohmann::json::parse(listed.second)) topics[row["topic"]] = row;
  for (const char* name : {"comuros/chat", "comuros/plan", "comuros/robot_state", "comuros/driver/waffle/goal",
                           "comuros/llm/request", "comuros/world/state"}) {
    ASSERT_EQ(topics.count(name), 1u) << name << " missing in " << listed.second;
    EXPECT_GE(topics[name]["writers"].get<int>() + topics[name]["readers"].get<int>(), 1) << name;
  }
  EXPECT_EQ(topics["comuros/robot_state"]["type"], "comuros::RobotState");
  EXPECT_EQ(topics["comuros/robot_state"]["writers"], 3);

  auto info = run({"topic", "info", "comuros/robot_state", "--json"});
  ASSERT_EQ(info.first, 0) << info.second;
  bool transient_writer = false;
  for (const auto& endpoint : nlohmann::json::parse(info.second)) {
    if (endpoint["kind"] == "writer") transient_writer = endpoint["durability"] == "transient_local";
    EXPECT_EQ(endpoint["partitions"][0], isolation_.partition);
  }
  EXPECT_TRUE(transient_writer) << info.second;

  auto echoed = run({"topic", "echo", "comuros/robot_state", "--count", "3", "--duration", "20"});
  ASSERT_EQ(echoed.first, 0) << echoed.second;
  std::set<std::string> robots;
  std::istringstream lines(echoed.second);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line.front() == '{') robots.insert(nlohmann::json::parse(line)["robot"].get<std::string>());
  }
  EXPECT_EQ(robots, (std::set<std::string>{"burger", "robot_dog", "waffle"})) << echoed.second;

  auto rate = run({"topic", "hz", "comuros/world/state", "--window", "1", "--duration", "2.5"});
  ASSERT_EQ(rate.first, 0) << rate.second;
  EXPECT_NE(rate.second.find(" Hz ("), std::string::npos) << rate.second;
  EXPECT_EQ(rate.second.find(": 0.00 Hz"), std::string::npos) << "the world state is published continuously";

  auto unknown = run({"topic", "echo", "comuros/nothing", "--settle", "300"});
  EXPECT_EQ(unknown.first, 1);
  EXPECT_NE(unknown.second.find("no writer of 'comuros/nothing'"), std::string::npos) << unknown.second;
}

}  // namespace
}  // namespace comuros
