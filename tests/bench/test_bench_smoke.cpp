// Smoke test of `comuros bench latency|scale|prompt|gateway`: each runs with
// tiny sizes as a real process and its JSON has the fields with sane values.
// No timing thresholds: speed targets live in the benchmarks' own output.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "comuros/process/process_group.h"
#include "comuros/testing/isolation.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
namespace fs = std::filesystem;

class BenchSmoke : public ::testing::Test {
 protected:
  void SetUp() override {
    isolation_ = testing::make_isolation();
    work_ = fs::temp_directory_path() / ("comuros-bench-smoke-" + std::to_string(getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(work_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(work_, ignored);
  }

  static std::string read(const fs::path& file) {
    std::ifstream in(file);
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
  }

  // Runs `comuros bench NAME ARGS... --json FILE --logs DIR` and returns the parsed JSON.
  json bench(const std::string& name, std::vector<std::string> args, bool with_logs = true) {
    const fs::path out = work_ / (name + ".json");
    args.insert(args.begin(), {"bench", name});
    args.insert(args.end(), {"--json", out.string()});
    if (with_logs) args.insert(args.end(), {"--logs", (work_ / "logs").string()});
    process::ProcessGroup group(work_ / "cli");
    auto child = group.start({"bench-" + name, fs::path(COMUROS_BIN_DIR) / "comuros", args,
                              {{"COMUROS_DOMAIN", std::to_string(isolation_.domain_id)},
                               {"COMUROS_PARTITION", isolation_.partition},
                               {"COMUROS_HOME", COMUROS_SOURCE_DIR}}});
    if (!child) {
      ADD_FAILURE() << child.error().message;
      return {};
    }
    int status = -1;
    testing::eventually([&] {
      const auto exited = group.reap();
      if (!exited.empty()) status = exited.front().second;
      return !exited.empty();
    }, 50s);
    const std::string output = read(child->log);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << output;
    EXPECT_NE(output.find("build"), std::string::npos) << "the table names the machine and build: " << output;
    const std::string text = read(out);
    try {
      return json::parse(text);
    } catch (const std::exception& error) {
      ADD_FAILURE() << "not JSON (" << error.what() << "): " << text << "\n" << output;
      return {};
    }
  }

  static void expect_machine(const json& result) {
    ASSERT_TRUE(result.contains("machine"));
    EXPECT_GE(result["machine"]["cores"].get<int>(), 1);
    EXPECT_FALSE(result["machine"]["cpu_model"].get<std::string>().empty());
    EXPECT_FALSE(result["machine"]["build_type"].get<std::string>().empty());
    EXPECT_EQ(result["machine"]["load_average"].size(), 3u);
  }
  static void expect_summary(const json& summary, size_t n) {
    EXPECT_EQ(summary["n"].get<size_t>(), n) << summary.dump();
    EXPECT_GT(summary["p50"].get<double>(), 0.0) << summary.dump();
    EXPECT_LE(summary["min"].get<double>(), summary["p50"].get<double>());
    EXPECT_LE(summary["p50"].get<double>(), summary["p99"].get<double>());
    EXPECT_LE(summary["p99"].get<double>(), summary["max"].get<double>());
  }

  testing::Isolation isolation_;
  fs::path work_;
};

TEST_F(BenchSmoke, PromptComparesOursWithTheOriginal) {
  const json result = bench("prompt", {"--turns", "1,30", "--teams", "3,12"}, false);
  expect_machine(result);
  ASSERT_EQ(result["history"].size(), 2u);
  ASSERT_EQ(result["team"].size(), 2u);
  const json& first = result["history"][0];
  const json& last = result["history"][1];
  EXPECT_EQ(first["turns"], 1);
  EXPECT_EQ(last["turns"], 30);
  EXPECT_EQ(result["team"][1]["robots"], 12);
  for (const json* point : {&first, &last, &result["team"][0], &result["team"][1]}) {
    EXPECT_GT((*point)["ours_json_tokens"].get<int>(), 100) << point->dump();
    EXPECT_GT((*point)["original_tokens"].get<int>(), 100) << point->dump();
  }
  // The original's prompt carries the whole history twice: it must grow with
  // the turns much faster than ours, which keeps 20 turns.
  const int original_growth = last["original_tokens"].get<int>() - first["original_tokens"].get<int>();
  const int our_growth = last["ours_text_tokens"].get<int>() - first["ours_text_tokens"].get<int>();
  EXPECT_GT(original_growth, our_growth) << result.dump();
  EXPECT_GT(result["team"][1]["ours_json_tokens"].get<int>(), result["team"][0]["ours_json_tokens"].get<int>());
  EXPECT_TRUE(result["targets"].contains("bounded_1_5x"));
}

TEST_F(BenchSmoke, GatewayMeasuresDirectAndThroughTheGateway) {
  const json result = bench("gateway", {"--runs", "5", "--concurrency", "4", "--slow-ms", "300"});
  expect_machine(result);
  expect_summary(result["direct_http_ms"], 5);
  expect_summary(result["through_gateway_ms"], 5);
  EXPECT_EQ(result["added_ms"]["n"], 5);
  const json& concurrent = result["concurrent"];
  EXPECT_EQ(concurrent["requests"], 4);
  EXPECT_GE(concurrent["single_request_ms"].get<double>(), 300.0);  // the provider's own delay
  EXPECT_GE(concurrent["wall_ms"].get<double>(), 300.0);
  EXPECT_GT(concurrent["requests_per_s"].get<double>(), 0.0);
}

TEST_F(BenchSmoke, LatencyMeasuresCommandEventAndRawHop) {
  const json result = bench("latency", {"--runs", "3", "--event-runs", "2", "--pings", "50"});
  expect_machine(result);
  expect_summary(result["dds_round_trip_ms"], 50);
  expect_summary(result["command_to_first_goal_ms"], 3);
  expect_summary(result["event_to_first_driver_command_ms"], 2);
  expect_summary(result["event_to_first_goal_ms"], 2);
  EXPECT_FALSE(result.contains("event_error")) << result.dump();
  // A pipeline of several hops cannot beat one raw hop.
  EXPECT_GT(result["command_to_first_goal_ms"]["p50"].get<double>(), result["dds_hop_ms"]["p50"].get<double>());
  EXPECT_EQ(result["command_ratio"]["hops"], 7);
  EXPECT_GT(result["command_ratio"]["p50"].get<double>(), 0.0);
}

TEST_F(BenchSmoke, ScaleStartsATeamAndDispatchesToAll) {
  const json result = bench("scale", {"--robots", "3", "--rounds", "2", "--idle-s", "2", "--timeout", "40"});
  expect_machine(result);
  EXPECT_EQ(result["robots"], 3);
  EXPECT_EQ(result["processes"], 10);  // 3 agents, 3 drivers, world, gateway, classifier, task manager
  EXPECT_GT(result["discovery"]["task_manager_sees_all_ms"].get<double>(), 0.0);
  EXPECT_EQ(result["rss_mb"]["agent"]["n"], 3);
  EXPECT_GT(result["rss_mb"]["agent"]["p50"].get<double>(), 1.0);
  EXPECT_GT(result["rss_mb"]["driver"]["p50"].get<double>(), 1.0);
  EXPECT_GE(result["idle"]["cpu_percent_of_one_core"].get<double>(), 0.0);
  EXPECT_TRUE(result["dispatch_to_all"]["all_in_progress"].get<bool>()) << result.dump();
  EXPECT_GT(result["dispatch_to_all"]["all_in_progress_ms"].get<double>(), 0.0);
  // Two rounds, the second from where the first left the robots.
  EXPECT_EQ(result["dispatch_to_all"]["rounds_measured"], 2) << result.dump();
  ASSERT_EQ(result["dispatch_to_all"]["per_round"].size(), 2u);
  EXPECT_EQ(result["dispatch_to_all"]["all_in_progress_ms_over_rounds"]["n"], 2);
  for (const json& round : result["dispatch_to_all"]["per_round"]) {
    EXPECT_EQ(round["robots_in_progress"], 3) << round.dump();
    EXPECT_GT(round["plan_ms"].get<double>(), 0.0) << round.dump();
  }
  EXPECT_EQ(result["dispatch_to_all"]["in_progress_ms"]["n"], 6);
  EXPECT_EQ(result["moving"]["cpu_percent_of_one_core"]["n"], 2) << result.dump();
  EXPECT_GT(result["moving"]["cpu_percent_of_one_core"]["p50"].get<double>(), 0.0);
  // The raw DDS baseline: as many bare peers as the system's processes, each answered.
  const json& dds = result["dds_baseline"];
  EXPECT_EQ(dds["processes"], 10) << result.dump();
  EXPECT_EQ(dds["rss_mb"]["n"], 10);
  EXPECT_GT(dds["all_answered_ms"].get<double>(), 0.0);
  EXPECT_EQ(dds["dispatch_to_all_ms"]["n"], 10);
  EXPECT_GT(dds["dispatch_to_all_ms"]["p50"].get<double>(), 0.0);
  EXPECT_GT(result["vs_dds"]["dispatch_to_all"].get<double>(), 0.0);
}

TEST_F(BenchSmoke, ScaleRunsWithADiscoveryServer) {
  const json result =
      bench("scale", {"--robots", "2", "--rounds", "1", "--idle-s", "2", "--timeout", "40", "--discovery-server", "--lease-ms", "4000"});
  EXPECT_TRUE(result["discovery_server"].get<bool>());
  EXPECT_EQ(result["lease_ms"], 4000);
  EXPECT_EQ(result["processes"], 9);  // the server, 2 agents, 2 drivers and the four services
  EXPECT_TRUE(result["idle"]["cpu_percent_by_kind"].contains("discovery-server")) << result.dump();
  EXPECT_TRUE(result["dispatch_to_all"]["all_in_progress"].get<bool>()) << result.dump();
  // The baseline runs with the server's settings too.
  EXPECT_EQ(result["dds_baseline"]["processes"], 8) << result.dump();
  EXPECT_GT(result["dds_baseline"]["all_answered_ms"].get<double>(), 0.0);
}

}  // namespace
}  // namespace comuros
