// Bad models during a whole mission (issue 11, docs/reliability.md "Bad
// models"): `comuros demo` on the canonical experiment with every route of
// the real gateway going to the fake provider over HTTP. The stand-in answers
// like a model would (ModelStandIn) except for one injected fault per test;
// each test asserts on what crossed DDS (chat, plan, task status, LLM
// requests and replies) and the demo's report.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include <nlohmann/json.hpp>

#include "comuros/fake_llm/fake_llm_server.h"
#include "demo_run.h"
#include "model_stand_in.h"

namespace comuros {
namespace {

using fake_llm::Fault;
using fake_llm::FakeLlmServer;
using fake_llm::Step;
using nlohmann::json;
using testing::DemoRun;
using testing::ModelStandIn;

// HTTP timeouts scaled down so a stall costs seconds, not minutes; no cache
// (each request must reach the fake provider), the audit log in the run's
// directory (inspected on failure).
struct GatewaySettings {
  double read_timeout_s = 10.0;
  int max_attempts = 3;
};

std::string write_gateway_config(const DemoRun& demo, const std::vector<std::string>& chain, GatewaySettings settings = {}) {
  json routes = json::object();
  for (const char* route : {"planner", "classifier", "robot_code", "vision"}) routes[route] = {{"models", chain}};
  const json config = {{"routes", routes},
                       {"http", {{"connect_timeout_s", 1.0}, {"read_timeout_s", settings.read_timeout_s}}},
                       {"retry",
                        {{"max_attempts", settings.max_attempts},
                         {"initial_backoff_s", 0.1},
                         {"max_backoff_s", 0.5},
                         {"jitter", 0.0},
                         {"max_retry_after_s", 2.0}}},
                       {"cooldown", {{"after_failures", 3}, {"seconds", 30}}},
                       {"structured_output", {{"repair_rounds", 1}, {"strict", true}}},
                       {"cache", {{"enabled", false}}},
                       {"audit_log", (demo.work_dir() / "llm-audit.jsonl").string()}};
  const std::filesystem::path file = demo.work_dir() / "llm.json";
  std::ofstream(file) << config.dump(2);
  return file.string();
}

std::string spec_of(const FakeLlmServer& server, const std::string& model) {
  return "openai:" + model + "@" + server.openai_base();
}

std::string chat_of(const json& report, const std::string& role) {
  std::string out;
  for (const json& line : report.value("chat", json::array())) {
    if (line.value("role", "") == role) out += line.value("text", "") + "\n";
  }
  return out;
}

// The mission's end state, as in the canonical test: completed, every task
// COMPLETED, the object back on the dog and both robots where they belong.
void expect_mission_completed(DemoRun& demo, int exit_code) {
  ASSERT_EQ(exit_code, 0) << "demo failed:\n" << demo.explain();
  EXPECT_TRUE(demo.report.value("completed", false)) << demo.report.dump(2);
  ASSERT_FALSE(demo.report["tasks"].empty());
  for (const json& task : demo.report["tasks"]) {
    // A failed step the task manager replanned stays in the report, CANCELLED, saying so.
    const bool replaced = task["status"] == "CANCELLED" &&
                          task.value("detail", "").find("replaced by a new plan") != std::string::npos;
    EXPECT_TRUE(task["status"] == "COMPLETED" || replaced) << task.dump();
  }
  const long place_done = demo.timeline.find("result", "waffle", "place_on", 0, DRIVER_OK);
  EXPECT_GE(place_done, 0) << "waffle never put the object back\n" << demo.timeline.dump();
}

// Every planner reply that crossed DDS, ok or not.
std::string planner_replies(DemoRun& demo) {
  std::string out;
  for (const LlmReply& reply : demo.llm_replies_of("planner")) {
    out += std::string(reply.ok() ? "ok " : "FAILED ") + reply.error() + " attempts=" + reply.attempts_json() + "\n";
  }
  return out;
}

Step reply_with(const std::string& content) {
  Step step;
  step.content = content;
  return step;
}

std::vector<std::string> base_args(const std::string& config) {
  return {"--scenario", "hardware_experiment", "--llm-config", config, "--timeout", "90"};
}

// --- garbage and truncated JSON -------------------------------------------------

TEST(BadModels, GarbageReplyIsRepairedAndTheMissionCompletes) {
  DemoRun demo("bad-model-garbage");
  FakeLlmServer fake;
  ModelStandIn model(demo);
  model.attach(fake);
  model.inject({"garbage", "planner", {}, [](const std::string&) {
                  return reply_with("Sure! The robots should go places. ~~~ <|im_end|> {{{ not json");
                }});
  const int code = demo.run(base_args(write_gateway_config(demo, {spec_of(fake, "fake-planner")})));
  expect_mission_completed(demo, code);
  EXPECT_TRUE(model.unused_injections().empty());
  // The gateway sent the garbage back with the validation error (repair round).
  EXPECT_GE(model.requests_containing("planner", "does not match the required JSON schema"), 1u)
      << planner_replies(demo);
  for (const LlmReply& reply : demo.llm_replies_of("planner")) EXPECT_TRUE(reply.ok()) << reply.error();
}

TEST(BadModels, JsonCutOffMidObjectIsRepairedAndTheMissionCompletes) {
  DemoRun demo("bad-model-cut-json");
  FakeLlmServer fake;
  ModelStandIn model(demo);
  model.attach(fake);
  // A reply that ends mid-object but says it stopped normally (a proxy or a
  // model that lost the thread): invalid JSON, so the gateway repairs it.
  model.inject({"cut JSON", "planner", {}, [](const std::string& valid) {
                  return reply_with(valid.substr(0, valid.size() / 2));
                }});
  const int code = demo.run(base_args(write_gateway_config(demo, {spec_of(fake, "fake-planner")})));
  expect_mission_completed(demo, code);
  EXPECT_TRUE(model.unused_injections().empty());
  EXPECT_GE(model.requests_containing("planner", "does not match the required JSON schema"), 1u)
      << planner_replies(demo);
}

TEST(BadModels, ReplyCutOffAtMaxTokensIsAskedAgainAndTheMissionCompletes) {
  DemoRun demo("bad-model-length");
  FakeLlmServer fake;
  ModelStandIn model(demo);
  model.attach(fake);
  model.inject({"finish_reason length", "planner", {}, [](const std::string& valid) {
                  Step step = reply_with(valid);
                  step.fault = Fault::kTruncated;  // half the content, finish_reason "length"
                  return step;
                }});
  const int code = demo.run(base_args(write_gateway_config(demo, {spec_of(fake, "fake-planner")})));
  expect_mission_completed(demo, code);
  EXPECT_TRUE(model.unused_injections().empty());
  // The gateway failed that reply (no model left in the chain); the task
  // manager asked again, telling the model what went wrong.
  const auto planner = demo.llm_replies_of("planner");
  ASSERT_FALSE(planner.empty());
  EXPECT_FALSE(planner.front().ok());
  EXPECT_NE(planner.front().error().find("cut off at max_tokens"), std::string::npos) << planner.front().error();
  EXPECT_GE(model.requests_containing("planner", "your previous answer could not be used"), 1u) << planner_replies(demo);
  EXPECT_NE(chat_of(demo.report, "task_manager").find("The planner model had trouble"), std::string::npos)
      << chat_of(demo.report, "task_manager");
}

// --- plans the verifier must refuse ----------------------------------------------

TEST(BadModels, PlanNamingARobotThatDoesNotExistIsRejectedAndAskedAgain) {
  DemoRun demo("bad-model-robot");
  FakeLlmServer fake;
  ModelStandIn model(demo);
  model.attach(fake);
  model.inject({"robot_cat", "planner", {}, [](const std::string& valid) {
                  return reply_with(std::regex_replace(valid, std::regex("\"waffle\""), "\"robot_cat\""));
                }});
  const int code = demo.run(base_args(write_gateway_config(demo, {spec_of(fake, "fake-planner")})));
  expect_mission_completed(demo, code);
  EXPECT_TRUE(model.unused_injections().empty());
  EXPECT_GE(model.requests_containing("planner", "Your previous plan was rejected"), 1u) << planner_replies(demo);
  EXPECT_GE(model.requests_containing("planner", "'robot_cat' is not a robot of this scenario"), 1u)
      << planner_replies(demo);
  EXPECT_LT(demo.timeline.find("assignment", "robot_cat", ""), 0) << "nothing may be sent to a robot that does not exist";
}

// The recovery plan without the quadruped's "sit": waffle's arm cannot reach
// the carrier of a standing quadruped (morphology).
std::string without_sit_step(const std::string& valid) {
  json plan = json::parse(valid);
  std::string sit_id;
  json steps = json::array();
  for (const json& step : plan["steps"]) {
    if (sit_id.empty() && step.value("task", "").rfind("sit", 0) == 0) {
      sit_id = step.value("id", "");
      continue;
    }
    steps.push_back(step);
  }
  for (json& step : steps) {
    json depends = json::array();
    for (const json& d : step.value("depends_on", json::array()))
      if (d != sit_id) depends.push_back(d);
    step["depends_on"] = depends;
  }
  for (json& goal : plan["goals"]) {
    json kept = json::array();
    for (const json& id : goal.value("steps", json::array()))
      if (id != sit_id) kept.push_back(id);
    goal["steps"] = kept;
  }
  plan["steps"] = steps;
  return plan.dump();
}

TEST(BadModels, RecoveryPlanViolatingMorphologyIsRejectedAndAskedAgain) {
  DemoRun demo("bad-model-morphology");
  FakeLlmServer fake;
  ModelStandIn model(demo);
  model.attach(fake);
  model.inject({"no sit", "planner",
                [](const json& context) { return !context.value("events", json::array()).empty(); },
                [](const std::string& valid) { return reply_with(without_sit_step(valid)); }});
  const int code = demo.run(base_args(write_gateway_config(demo, {spec_of(fake, "fake-planner")})));
  expect_mission_completed(demo, code);
  EXPECT_TRUE(model.unused_injections().empty()) << "the recovery plan was never asked for";
  EXPECT_GE(model.requests_containing("planner", "robot_dog must be sitting"), 1u) << planner_replies(demo);
  const long sit_done = demo.timeline.find("result", "robot_dog", "sit", 0, DRIVER_OK);
  const long place = demo.timeline.find("goal", "waffle", "place_on");
  ASSERT_GE(sit_done, 0) << demo.timeline.dump();
  EXPECT_LT(sit_done, place) << "the dog sits before waffle places the object on it\n" << demo.timeline.dump();
}

// --- robot programs the agent must refuse or stop -----------------------------------

TEST(BadModels, ProgramCallingAnUnknownPrimitiveIsRefusedAndRegenerated) {
  DemoRun demo("bad-model-primitive");
  FakeLlmServer fake;
  ModelStandIn model(demo);
  model.attach(fake);
  model.inject({"teleport", "robot_code", {}, [](const std::string&) {
                  return reply_with("```lua\nteleport(\"bottle\")\n```");
                }});
  const int code = demo.run(base_args(write_gateway_config(demo, {spec_of(fake, "fake-coder")})));
  expect_mission_completed(demo, code);
  EXPECT_TRUE(model.unused_injections().empty());
  // The agent's checker refused it before anything moved and asked again with the error.
  EXPECT_GE(model.requests_containing("robot_code", "teleport"), 1u) << "no re-ask carrying the checker's error";
  for (const auto& entry : demo.timeline.entries) EXPECT_NE(entry.primitive, "teleport");
}

TEST(BadModels, ProgramLoopingForeverIsStoppedFailedAndReplanned) {
  DemoRun demo("bad-model-loop");
  FakeLlmServer fake;
  ModelStandIn model(demo);
  model.attach(fake);
  // The last program of the mission (waffle's resumed trip), so no stop cuts the loop short.
  model.inject({"endless loop", "robot_code",
                [](const json& context) { return context.value("task", "").rfind("resume go to", 0) == 0; },
                [](const std::string&) {
                  return reply_with("local n = 0\nwhile true do n = n + 1 end\n");
                }});
  const int code = demo.run(base_args(write_gateway_config(demo, {spec_of(fake, "fake-coder")})));
  expect_mission_completed(demo, code);
  EXPECT_TRUE(model.unused_injections().empty());
  // The sandbox stopped it: FAILED with the reason, then the step was replanned.
  std::string failed;
  for (const TaskStatus& status : demo.task_statuses()) {
    if (status.state() == TASK_FAILED) failed += status.task_id() + " " + status.robot() + ": " + status.detail() + "\n";
  }
  EXPECT_NE(failed, "") << "the endless program must end FAILED";
  EXPECT_TRUE(failed.find("budget") != std::string::npos || failed.find("time") != std::string::npos) << failed;
  EXPECT_NE(chat_of(demo.report, "task_manager").find("failed"), std::string::npos) << chat_of(demo.report, "task_manager");
}

// --- a stalled provider, a provider down for the whole run ---------------------------

// The first planning request stalls longer than the gateway's read timeout
// (scaled: 1 s for a 12 s stall; `RealSixtySecondStall` below is the real
// thing): the timeout fires, the request is retried, the user is told.
// libcurl's low-speed check averages over a few seconds that include the
// upload of the prompt, so with a large prompt a 1 s read timeout fires
// after ~5 s; the stall is longer than that.
TEST(BadModels, StalledReplyTimesOutIsRetriedAndTheUserIsTold) {
  DemoRun demo("bad-model-stall");
  FakeLlmServer fake;
  ModelStandIn model(demo);
  model.attach(fake);
  model.inject({"stall", "planner", {}, [](const std::string& valid) {
                  Step step = reply_with(valid);
                  step.delay_ms = 12000;
                  return step;
                }});
  GatewaySettings settings;
  settings.read_timeout_s = 1.0;
  const int code = demo.run(base_args(write_gateway_config(demo, {spec_of(fake, "fake-planner")}, settings)));
  expect_mission_completed(demo, code);
  EXPECT_TRUE(model.unused_injections().empty());
  const auto planner = demo.llm_replies_of("planner");
  ASSERT_FALSE(planner.empty());
  EXPECT_TRUE(planner.front().ok()) << planner.front().error();
  EXPECT_GE(planner.front().retries(), 1u);
  const std::string said = chat_of(demo.report, "task_manager");
  EXPECT_NE(said.find("The planner model had trouble"), std::string::npos) << said;
  EXPECT_NE(said.find("answered after retrying"), std::string::npos) << said;
}

TEST(BadModels, ProviderDownForTheWholeRunTriesTheChainThenTellsTheUser) {
  DemoRun demo("bad-model-down");
  FakeLlmServer unavailable({{}, [] {
                               Step step;
                               step.fault = Fault::kStatus;
                               step.status = 503;
                               step.error_message = "the service is overloaded";
                               return step;
                             }(), 4});
  FakeLlmServer dropping({{}, [] {
                            Step step;
                            step.fault = Fault::kDrop;
                            return step;
                          }(), 4});
  const std::string first = spec_of(unavailable, "primary");
  const std::string second = spec_of(dropping, "secondary");
  GatewaySettings settings;
  settings.max_attempts = 2;
  const auto started = std::chrono::steady_clock::now();
  const int code = demo.run(base_args(write_gateway_config(demo, {first, second}, settings)));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_NE(code, 0) << "a mission no model could plan is not completed";
  EXPECT_FALSE(demo.report.value("completed", true));
  // Tried in order: the first model before the second.
  ASSERT_GT(unavailable.request_count(), 0u);
  ASSERT_GT(dropping.request_count(), 0u);
  EXPECT_LE(unavailable.requests().front().at_unix_s, dropping.requests().front().at_unix_s);
  // The user is told, naming the providers and the errors, and asked for help.
  const std::string said = chat_of(demo.report, "task_manager");
  EXPECT_NE(said.find("I could not plan"), std::string::npos) << said;
  EXPECT_NE(said.find(first), std::string::npos) << said;
  EXPECT_NE(said.find(second), std::string::npos) << said;
  EXPECT_NE(said.find("503"), std::string::npos) << said;
  EXPECT_NE(said.find("I need help"), std::string::npos) << said;
  // The report says why, and the demo did not wait for its timeout.
  const std::string reason = demo.report.value("reason", "");
  EXPECT_NE(reason.find("could not plan"), std::string::npos) << reason;
  EXPECT_NE(reason.find(first), std::string::npos) << reason;
  EXPECT_LT(seconds, 60.0) << "no silent stall until the demo's timeout";
  for (const LlmReply& reply : demo.llm_replies_of("planner")) EXPECT_FALSE(reply.ok());
}

// The real thing, with the shipped gateway configuration (deploy/llm.json's
// timeouts and retries): the first planning request stalls 60 s. The read
// timeout must fire well before the task manager's 60 s deadline, so the
// retry still plans the mission.
TEST(BadModelsSlow, RealSixtySecondStallWithTheShippedTimeouts) {
  DemoRun demo("bad-model-stall-60");
  FakeLlmServer fake;
  ModelStandIn model(demo);
  model.attach(fake);
  model.inject({"60 s stall", "planner", {}, [](const std::string& valid) {
                  Step step = reply_with(valid);
                  step.delay_ms = 60000;
                  return step;
                }});
  std::ifstream shipped_in(std::filesystem::path(COMUROS_SOURCE_DIR) / "deploy" / "llm.json");
  json config = json::parse(shipped_in, nullptr, true, /*ignore_comments=*/true);
  for (auto& [route, chain] : config["routes"].items()) chain = {{"models", {spec_of(fake, "fake-planner")}}};
  config["cache"] = {{"enabled", false}};
  config["audit_log"] = (demo.work_dir() / "llm-audit.jsonl").string();
  const std::filesystem::path file = demo.work_dir() / "llm.json";
  std::ofstream(file) << config.dump(2);
  const int code = demo.run({"--scenario", "hardware_experiment", "--llm-config", file.string(), "--timeout", "150"},
                            std::chrono::seconds(200));
  expect_mission_completed(demo, code);
  EXPECT_TRUE(model.unused_injections().empty());
  const std::string said = chat_of(demo.report, "task_manager");
  EXPECT_NE(said.find("answered after retrying"), std::string::npos) << said;
}

}  // namespace
}  // namespace comuros
