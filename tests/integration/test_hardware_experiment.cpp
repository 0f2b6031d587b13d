// The canonical mission (paper, section IV) as separate processes: the order
// of what happened is read from what crossed DDS, not from logs.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <signal.h>
#include <cerrno>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"
#include "comuros/process/process_group.h"
#include "comuros/testing/isolation.h"
#include "demo_run.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

TEST(HardwareExperiment, RecoversTheFallenObjectAndResumesBothTasks) {
  testing::DemoRun demo("mission");
  ASSERT_EQ(demo.run({"--scenario", "hardware_experiment"}), 0) << "demo failed:\n" << demo.explain();
  testing::Timeline& timeline = demo.timeline;
  const nlohmann::json& report = demo.report;
  EXPECT_TRUE(report["completed"].get<bool>());
  ASSERT_FALSE(report["tasks"].empty());
  for (const auto& task : report["tasks"]) EXPECT_EQ(task["status"], "COMPLETED") << task.dump();
  ASSERT_EQ(report["goals"].size(), 2u);
  // Both commands are independent tasks when given; the recovery makes them one sequential plan.
  for (const auto& goal : report["goals"]) {
    ASSERT_FALSE(goal["classifications"].empty()) << goal.dump();
    EXPECT_EQ(goal["classifications"][0], "independent") << goal.dump();
    EXPECT_EQ(goal["classification"], goal["classifications"].back()) << goal.dump();
  }
  std::set<std::string> roles;
  for (const auto& line : report["chat"]) roles.insert(line["role"].get<std::string>());
  for (const char* role : {"user", "task_manager", "event", "robot"}) EXPECT_EQ(roles.count(role), 1u) << role;
  EXPECT_GE(report["processes"].size(), 10u);

  // What crossed DDS, in order.
  constexpr int kOk = DRIVER_OK;
  const long dog_walk = timeline.find("goal", "robot_dog", "carry_to");
  ASSERT_GE(dog_walk, 0) << timeline.dump();
  const long dog_cancel = timeline.find("cancel", "robot_dog", "", dog_walk);
  const long waffle_cancel = timeline.find("cancel", "waffle", "");
  ASSERT_GE(dog_cancel, 0) << "the dog's running action must be cancelled at its driver\n" << timeline.dump();
  ASSERT_GE(waffle_cancel, 0) << "waffle's running action must be cancelled at its driver\n" << timeline.dump();
  const long sit_done = timeline.find("result", "robot_dog", "sit", dog_cancel, kOk);
  ASSERT_GE(sit_done, 0) << timeline.dump();
  const long pick_done = timeline.find("result", "waffle", "pick", waffle_cancel, kOk);
  ASSERT_GE(pick_done, 0) << timeline.dump();
  const long place = timeline.find("goal", "waffle", "place_on", pick_done);
  ASSERT_GE(place, 0) << timeline.dump();
  EXPECT_LT(sit_done, place) << "the dog sits before waffle places the object on it\n" << timeline.dump();
  const long place_done = timeline.find("result", "waffle", "place_on", place, kOk);
  ASSERT_GE(place_done, 0) << timeline.dump();
  const long stand = timeline.find("goal", "robot_dog", "stand", place_done);
  ASSERT_GE(stand, 0) << "the dog stands up after the object is back\n" << timeline.dump();
  const long stand_done = timeline.find("result", "robot_dog", "stand", stand, kOk);
  ASSERT_GE(stand_done, 0) << timeline.dump();
  const long resumed_carry = timeline.find_last("goal", "robot_dog", "carry_to");
  EXPECT_GT(resumed_carry, stand_done) << "the carry resumes after the stand-up\n" << timeline.dump();
  EXPECT_GE(timeline.find("result", "robot_dog", "carry_to", resumed_carry, kOk), 0) << timeline.dump();
  const long waffle_resume = timeline.find_last("goal", "waffle", "go_to");
  EXPECT_GT(waffle_resume, place_done) << "waffle resumes going to the bottle after helping\n" << timeline.dump();
  EXPECT_GE(timeline.find("result", "waffle", "go_to", waffle_resume, kOk), 0) << timeline.dump();
  for (const auto& [key, ids] : demo.assignment_ids) EXPECT_EQ(ids.size(), 1u) << key << " got several assignment ids";
}


TEST(Demo, CtrlCStopsEveryProcessItStarted) {
  const auto isolation = testing::make_isolation();
  dds::Participant participant(testing::participant_options(isolation, "ctrl-c-observer"));
  std::mutex mutex;
  std::set<std::string> ready;
  dds::Reader<ServiceStatus> services(participant, topics::kServiceStatus, [&](const ServiceStatus& s) {
    std::lock_guard<std::mutex> lock(mutex);
    if (s.state() == "ready") ready.insert(s.name());
  });
  const fs::path work = fs::temp_directory_path() / ("comuros-ctrl-c-" + std::to_string(getpid()));
  fs::create_directories(work);
  process::ProcessGroup group(work / "logs");
  auto demo = group.start({"comuros-demo", fs::path(COMUROS_BIN_DIR) / "comuros",
                           {"demo", "--report", (work / "report.json").string(), "--no-color", "--logs",
                            (work / "logs" / "system").string()},
                           {{"COMUROS_DOMAIN", std::to_string(isolation.domain_id)},
                            {"COMUROS_PARTITION", isolation.partition},
                            {"COMUROS_HOME", COMUROS_SOURCE_DIR}}});
  ASSERT_TRUE(demo) << demo.error().message;
  ASSERT_TRUE(testing::eventually([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return ready.size() >= 10;
  }, 60s)) << "the system did not come up";
  ASSERT_EQ(kill(demo->pid, SIGINT), 0);
  int status = -1;
  ASSERT_TRUE(testing::eventually([&] {
    const auto exited = group.reap();
    if (!exited.empty()) status = exited.front().second;
    return !exited.empty();
  }, 30s)) << "the demo did not stop on SIGINT";
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0) << "an interrupted mission is not a completed one";
  std::ifstream report_in(work / "report.json");
  ASSERT_TRUE(report_in) << "the report is written on Ctrl-C too";
  const nlohmann::json report = nlohmann::json::parse(report_in);
  EXPECT_FALSE(report["completed"].get<bool>());
  ASSERT_GE(report["processes"].size(), 10u);
  for (const auto& child : report["processes"]) {
    const pid_t pid = child["pid"].get<pid_t>();
    EXPECT_TRUE(kill(pid, 0) == -1 && errno == ESRCH) << child["name"] << " (pid " << pid << ") is still running";
  }
  std::error_code ignored;
  fs::remove_all(work, ignored);
}

}  // namespace
}  // namespace comuros
