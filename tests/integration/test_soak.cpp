// `comuros soak` as a child process on its own domain/partition: a 60 s soak
// with faults finishes rounds with nothing stuck and samples every process;
// a soak whose world simulation is frozen (alive, never answering) must
// report the stalled step and fail. Figures of the long run: docs/reliability.md, "Soak".
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "comuros/testing/isolation.h"
#include "demo_run.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using nlohmann::json;

class SoakRun {
 public:
  explicit SoakRun(const std::string& name)
      : isolation_(testing::make_isolation()),
        work_(fs::temp_directory_path() / ("comuros-soak-" + name + "-" + std::to_string(getpid()))) {
    fs::remove_all(work_);
    fs::create_directories(work_);
  }
  ~SoakRun() {
    if (keep_) {
      std::cout << "[soak] logs kept in " << work_ << std::endl;
      return;
    }
    std::error_code ignored;
    fs::remove_all(work_, ignored);
  }
  const fs::path& work() const { return work_; }

  // Runs `comuros soak ARGS --json FILE --logs DIR`; returns its exit code (-1: did not end in time).
  int run(std::vector<std::string> args, std::chrono::seconds timeout) {
    args.insert(args.begin(), "soak");
    args.insert(args.end(), {"--json", (work_ / "soak.json").string(), "--logs", (work_ / "logs" / "system").string()});
    const int status = testing::run_comuros(work_ / "logs", "comuros-soak", args, isolation_, timeout);
    std::ifstream log(work_ / "logs" / "comuros-soak.log");
    std::stringstream buffer;
    buffer << log.rdbuf();
    output = buffer.str();
    std::ifstream in(work_ / "soak.json");
    if (in) report = json::parse(in, nullptr, false);
    if (status == -1 || ::testing::Test::HasFailure()) keep_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  void keep() { keep_ = true; }

  std::string output;
  json report;

 private:
  testing::Isolation isolation_;
  fs::path work_;
  bool keep_ = false;
};

std::string seed() {
  const char* text = std::getenv("COMUROS_SOAK_SEED");
  return text != nullptr && *text != '\0' ? text : "4242";
}

TEST(Soak, SixtySecondsWithFaultsCompleteRoundsWithNothingStuckAndEveryProcessSampled) {
  SoakRun soak("faults");
  std::cout << "[soak] seed " << seed() << " (COMUROS_SOAK_SEED=S replays another)" << std::endl;
  // The scenario's own soak file; faults every 10-30 s, so two to five of them in the minute.
  const int code = soak.run({"--scenario", "hardware_experiment", "--seconds", "60", "--seed", seed(), "--disrupt-every",
                             "20", "--warmup-s", "15", "--sample-every-s", "2"},
                            85s);
  ASSERT_FALSE(soak.report.is_discarded()) << soak.output;
  ASSERT_TRUE(soak.report.is_object()) << soak.output;
  EXPECT_EQ(code, 0) << soak.output;
  const json& r = soak.report;
  EXPECT_GT(r["rounds_completed"].get<int>(), 0) << soak.output;
  EXPECT_EQ(r["rounds_timed_out"].get<int>(), 0) << soak.output;
  EXPECT_TRUE(r["stuck"].empty()) << soak.output;
  EXPECT_TRUE(r["passed"].get<bool>()) << soak.output;
  ASSERT_GE(r["disruptions"].size(), 1u) << soak.output;
  for (const json& d : r["disruptions"]) {
    if (d["kind"] == "kill") {
      EXPECT_TRUE(d["recovered"].get<bool>()) << d.dump() << "\n" << soak.output;
    }
  }
  // Every process of the system (4 services, a driver and an agent per robot) was sampled after its warm-up.
  std::set<std::string> sampled;
  for (const json& p : r["processes"]) {
    if (p["samples"].get<int>() > 0) sampled.insert(p["name"].get<std::string>());
  }
  EXPECT_EQ(sampled.size(), 4u + 2u * 3u) << r["processes"].dump();
  bool warmed = false;
  for (const json& p : r["processes"]) {
    if (p["incarnation"] == 0 && !p["warmup_rss_kb"].is_null()) warmed = true;
    for (const json& sample : p["rss_kb"]) EXPECT_GT(sample[1].get<long>(), 0);
  }
  EXPECT_TRUE(warmed) << "no incarnation has a sample after its warm-up\n" << soak.output;
}

TEST(Soak, AFrozenWorldSimulationIsReportedAsAStuckStepAndFailsTheRun) {
  SoakRun soak("frozen");
  // The world simulation stopped with SIGSTOP 6 s into the rounds: every process is alive, the
  // drivers' world commands are never answered (their timeout is at least 30 s), no robot moves.
  // The task manager's watchdog (4 s here) must flag the step in progress, and the soak must say so.
  const fs::path config = soak.work() / "frozen.json";
  std::ofstream(config) << R"json({
    "minutes": 1, "warmup_s": 5, "sample_every_s": 2, "table_every_s": 10,
    "disrupt_every_s": 1000, "first_disruption_s": 6, "round_timeout_s": 25, "watchdog_s": 4,
    "rounds": [["waffle go to the bottle", "robot_dog carry the green object on your back to (4, 0)"],
               ["waffle go to (0.6, 1.2)", "robot_dog carry the green object on your back to (0, 0)"]],
    "faults": [{"kind": "freeze", "process": "world-sim"}]
  })json";
  const int code = soak.run({"--scenario", "hardware_experiment", "--config", config.string(), "--seconds", "40",
                             "--seed", seed()},
                            85s);
  ASSERT_TRUE(soak.report.is_object()) << soak.output;
  EXPECT_EQ(code, 1) << soak.output;
  EXPECT_FALSE(soak.report["passed"].get<bool>()) << soak.output;
  ASSERT_EQ(soak.report["disruptions"].size(), 1u) << soak.output;
  EXPECT_EQ(soak.report["disruptions"][0]["kind"], "freeze");
  bool watchdog = false;
  for (const json& s : soak.report["stuck"]) {
    if (s["source"] == "watchdog" && !s["step"].get<std::string>().empty() && !s["robots"].get<std::string>().empty() &&
        s["stuck_s"].get<double>() >= 4.0) {
      watchdog = true;
    }
  }
  EXPECT_TRUE(watchdog) << "no stalled step reported\n" << soak.report["stuck"].dump(2) << "\n" << soak.output;
}

}  // namespace
}  // namespace comuros
