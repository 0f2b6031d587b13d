// The whole harness on a small dataset (the hardware experiment's scenario):
// through the fake provider replaying recorded answers (real HTTP, the
// gateway's Router, plan reader, verifier, re-asking after a rejected plan),
// and through the builtin model on the main and replanning sets with
// several workers. Reports: JSON, table and PNG.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include "comuros/evaluation/dataset.h"
#include "comuros/evaluation/model_ask.h"
#include "comuros/evaluation/report.h"
#include "comuros/evaluation/runner.h"
#include "comuros/fake_llm/fake_llm_server.h"

namespace comuros::evaluation {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kHardware = fs::path(COMUROS_SOURCE_DIR) / "scenarios" / "hardware_experiment";

json step_truth(const std::string& id, const json& assignees, const json& match, const json& after = json::array(),
                const std::string& kind = "task") {
  return {{"id", id}, {"kind", kind}, {"assignees", assignees}, {"match", match}, {"after", after}};
}

json main_tasks() {
  return json::array(
      {{{"id", "go"}, {"command", "waffle go to the bottle"}, {"classification", {"independent"}}, {"why", "waffle is named"},
        {"plans", {{{"steps", {step_truth("go", {"waffle"}, {"go|drive|move", "bottle"})}}}}}},
       {{"id", "carry"}, {"command", "robot_dog carry the green object on your back to (4, 0)"}, {"classification", {"independent"}},
        {"why", "the object is on the dog's carrier"},
        {"plans", {{{"steps", {step_truth("carry", {"robot_dog"}, {"carry|deliver", "green", "4"})}}}}}},
       {{"id", "no-arm"}, {"command", "burger pick the bottle"}, {"classification", {"infeasible"}},
        {"why", "burger has no arm; the user named burger"}}});
}

json replanning_tasks() {
  return json::array({{{"id", "recover"},
                       {"setup", {"waffle go to the bottle", "robot_dog carry the green object on your back to (4, 0)"}},
                       {"event", "the green object fell on the floor at (1.5, 0)"},
                       {"classification", {"sequential", "independent"}},
                       {"why", "the paper's recovery: the short arm reaches the carrier only while the dog sits"},
                       {"plans", {{{"steps", {
                           step_truth("stop-dog", {"robot_dog"}, json::array(), json::array(), "stop"),
                           step_truth("stop-waffle", {"waffle"}, json::array(), json::array(), "stop"),
                           step_truth("sit", {"robot_dog"}, {"sit"}, {"stop-dog"}),
                           step_truth("pick", {"waffle"}, {"pick", "green"}, {"stop-waffle"}),
                           step_truth("place", {"waffle"}, {"place|put", "robot_dog|dog"}, {"sit", "pick"}),
                           step_truth("resume-carry", {"robot_dog"}, {"carry", "green"}, {"place"}),
                           step_truth("resume-go", {"waffle"}, {"go", "bottle"}, {"place"})}}}}}}});
}

class HarnessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("COMUROS_HOME", COMUROS_SOURCE_DIR, 1);
    dir_ = fs::temp_directory_path() / ("comuros-harness-" + std::to_string(::getpid()) + "-" + std::to_string(counter_++));
    write("main", main_tasks());
    write("replanning", replanning_tasks());
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& set, const json& tasks) {
    fs::create_directories(dir_ / set / "hardware");
    std::ofstream(dir_ / set / "hardware" / "tasks.json") << json{{"scenario", kHardware.string()}, {"tasks", tasks}}.dump(1);
  }
  Dataset dataset(const std::string& set) {
    auto loaded = load_dataset(dir_, set);
    EXPECT_TRUE(loaded) << loaded.error().message;
    return loaded ? std::move(*loaded) : Dataset{};
  }
  fs::path dir_;
  static inline int counter_ = 0;
};

// A recorded answer in the json profile's schema.
std::string answer(const std::string& classification, const std::vector<json>& steps, const std::string& reason = "") {
  json step_ids = json::array();
  for (const json& s : steps) step_ids.push_back(s["id"]);
  return json{{"goals", {{{"id", "g1"}, {"text", "the command"}, {"classification", classification}, {"reason", reason}, {"steps", step_ids}}}},
              {"steps", json(steps)}, {"cancel_goals", json::array()}, {"message", "ok"}}.dump();
}
json step(const std::string& id, const std::string& robot, const std::string& task) {
  return {{"id", id}, {"kind", "task"}, {"assignees", {robot}}, {"task", task}, {"depends_on", json::array()}, {"resumes", ""}, {"goal", "g1"}};
}

TEST_F(HarnessTest, RecordedAnswersThroughTheFakeProvider) {
  fake_llm::FakeLlmServer server;
  auto ok = [](const std::string& content) {
    fake_llm::Step s;
    s.content = content;
    return s;
  };
  server.script({
      ok(answer("independent", {step("s1", "waffle", "go to bottle")})),
      // waffle has no carrier: the verifier rejects this, the planner asks again with the problem ...
      ok(answer("independent", {step("s1", "waffle", "carry green_object to (4,0)")})),
      // ... and the second answer is right.
      ok(answer("independent", {step("s1", "robot_dog", "carry green_object to (4,0)")})),
      // burger has no arm: rejected twice, the task is failed.
      ok(answer("independent", {step("s1", "burger", "pick bottle")})),
      ok(answer("independent", {step("s1", "burger", "pick bottle")})),
  });
  const fs::path config = dir_ / "llm.json";
  std::ofstream(config) << json{{"routes", {{"planner", {{"models", {"builtin"}}}}}},
                                {"retry", {{"max_attempts", 1}}},
                                {"audit_log", ""},
                                {"prices_per_million_tokens", {{"fake-planner", {{"prompt", 1.0}, {"completion", 2.0}}}}}}.dump();
  auto ask = model_ask({"openai:fake-planner@" + server.openai_base(), config.string(), "-"});
  ASSERT_TRUE(ask) << ask.error().message;
  RunOptions options;
  options.workers = 1;  // the script answers in request order
  const BenchResult result = run_benchmark(dataset("main"), options, *ask);
  ASSERT_EQ(result.runs.size(), 3u);
  EXPECT_EQ(server.request_count(), 5u);

  const TaskRun& go = result.runs[0];
  EXPECT_EQ(go.task, "go");
  EXPECT_EQ(go.attempts, 1);
  EXPECT_EQ(go.score.correct, 1.0) << go.plan.dump();
  const TaskRun& carry = result.runs[1];
  EXPECT_EQ(carry.attempts, 2);
  EXPECT_EQ(carry.score.correct, 1.0) << carry.plan.dump();
  const TaskRun& no_arm = result.runs[2];
  EXPECT_EQ(no_arm.attempts, 2);
  EXPECT_FALSE(no_arm.plan["valid"].get<bool>());
  EXPECT_EQ(no_arm.score.correct, 0.0);
  EXPECT_EQ(no_arm.score.ta, 0.0);
  EXPECT_EQ(no_arm.score.exec, 0.0) << "the verifier fails burger's pick";

  // The real prompt went out: the command, and after a rejection the problem.
  const auto requests = server.requests();
  EXPECT_NE(requests[0].body.dump().find("waffle go to the bottle"), std::string::npos);
  EXPECT_NE(requests[2].body.dump().find("waffle"), std::string::npos);
  EXPECT_NE(requests[2].body.dump().find("carry"), std::string::npos);

  const json report = report_json(result);
  const json& aggregate = report["aggregate"];
  EXPECT_DOUBLE_EQ(aggregate["correctness"].get<double>(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(aggregate["ta"].get<double>(), 2.0 / 3.0);
  const auto prompt = aggregate["prompt_tokens"].get<uint64_t>();
  const auto completion = aggregate["completion_tokens"].get<uint64_t>();
  EXPECT_GT(prompt, 0u);
  EXPECT_GT(completion, 0u);
  EXPECT_NEAR(aggregate["cost_usd"].get<double>(), (static_cast<double>(prompt) * 1.0 + static_cast<double>(completion) * 2.0) / 1e6, 1e-9);
  EXPECT_EQ(report["scenarios"][0]["tasks"].size(), 3u);
  EXPECT_EQ(report["scenarios"][0]["tasks"][2]["summary"]["correctness"].get<double>(), 0.0);
}

TEST_F(HarnessTest, BuiltinModelOnMainAndReplanningSetsWithWorkers) {
  auto ask = model_ask({"builtin", "", "-"});
  ASSERT_TRUE(ask) << ask.error().message;
  RunOptions options;
  options.workers = 4;
  options.repeats = 3;
  const Dataset main_set = dataset("main");
  const BenchResult main_result = run_benchmark(main_set, options, *ask);
  ASSERT_EQ(main_result.runs.size(), 9u);
  for (const TaskRun& run : main_result.runs) {
    EXPECT_EQ(run.score.correct, 1.0) << run.task << ": " << run.plan.dump() << " " << run.score.to_json().dump();
  }
  const BenchResult replan = run_benchmark(dataset("replanning"), options, *ask);
  ASSERT_EQ(replan.runs.size(), 3u);
  for (const TaskRun& run : replan.runs) {
    EXPECT_TRUE(run.setup_ok);
    EXPECT_EQ(run.score.correct, 1.0) << run.plan.dump() << " " << run.score.to_json().dump();
  }

  const std::string table = report_table({main_result, replan});
  EXPECT_NE(table.find("ALL"), std::string::npos);
  EXPECT_NE(table.find("hardware"), std::string::npos);
  const fs::path png = dir_ / "plot.png";
  ASSERT_TRUE(write_correctness_plot({main_result, replan}, png));
  const cv::Mat image = cv::imread(png.string());
  EXPECT_FALSE(image.empty());
  EXPECT_GT(image.cols, 600);
}

}  // namespace
}  // namespace comuros::evaluation
