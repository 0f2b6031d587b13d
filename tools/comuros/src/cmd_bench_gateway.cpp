// `comuros bench gateway`: what the LLM gateway adds to a model call. Starts
// the fake OpenAI-compatible provider (comuros-fake-llm, one instant and one
// slow instance) and a real comuros-llm-gateway process, then measures
//  - added latency: a request through DDS + gateway minus a direct HTTP call
//    to the same instant provider (both sequential, same messages);
//  - throughput: C concurrent slow requests, whose wall time should be about
//    one slow request's when the gateway runs them in parallel.
#include <cstdio>
#include <fstream>
#include <thread>

#include <comuros_idl/LlmPubSubTypes.h>

#include "bench_processes.h"
#include "bench_registry.h"
#include "comuros/bench/machine.h"
#include "comuros/bench/stats.h"
#include "comuros/bench/table.h"
#include "comuros/dds/request_reply.h"
#include "comuros/dds/topics.h"
#include "comuros/gateway/http_client.h"
#include "comuros/json_file.h"
#include "comuros/paths.h"
#include "comuros/process/process_group.h"
#include "comuros/service/args.h"

namespace comuros::cli {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr const char* kUsage = "[--runs N] [--concurrency C] [--slow-ms MS] [--config FILE] [--logs DIR] [--json FILE|-]";

int usage_error(const std::string& message) { return bench_usage_error("gateway", kUsage, message); }

int fail(const std::string& message) { return bench_failure("gateway", message); }


double ms_since(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

// Starts comuros-fake-llm answering every request after `delay_ms`; returns its OpenAI base URL.
Expected<std::string> start_fake(process::ProcessGroup& group, const std::string& name, int delay_ms) {
  const auto script = group.log_dir() / (name + ".json");
  std::ofstream(script) << json{{"fallback", {{"content", "ok"}, {"delay_ms", delay_ms}}}}.dump() << "\n";
  const auto fake = process::executable_dir() / "comuros-fake-llm";
  if (!std::filesystem::exists(fake)) {
    return make_error(ErrorCode::kNotFound, fake.string() + " not found: the fake provider is built with the tests "
                                                            "(configure with -DCOMUROS_BUILD_TESTS=ON)");
  }
  auto child = group.start({name, fake, {"--script", script.string()}, {}});
  if (!child) return child.error();
  auto rest = wait_for_log_line(child->log, "OpenAI base URL ", 10s);
  if (!rest) return make_error(ErrorCode::kTimeout, name + " did not print its URL within 10 s (log " + child->log.string() + ")");
  return rest->substr(0, rest->find(','));
}

json chat_body(const json& messages) {
  return {{"model", "fake"}, {"messages", messages}, {"temperature", 0.5}, {"max_tokens", 64}};
}

int bench_gateway(int argc, char** argv) {
  auto args = service::Args::parse(argc, argv, {"runs", "concurrency", "slow-ms", "config", "logs", "json"}, 3);
  if (!args) return usage_error(args.error().message);
  auto runs = integer_option(*args, "runs", 200, 1, 100000);
  if (!runs) return usage_error(runs.error().message);
  auto concurrency = integer_option(*args, "concurrency", 32, 1, 1024);
  if (!concurrency) return usage_error(concurrency.error().message);
  auto slow_ms = integer_option(*args, "slow-ms", 500, 1, 60000);
  if (!slow_ms) return usage_error(slow_ms.error().message);
  const bench::MachineInfo machine = bench::machine_info();

  // The shipped configuration with the routes pointed at the fakes; the cache
  // is off so every request reaches the provider, the audit log stays on (in
  // the log folder) because a real gateway writes it.
  const std::string config_file = args->get("config", (home_dir() / "deploy" / "llm.json").string());
  auto config = read_json_file(config_file);
  if (!config) return usage_error(config.error().message);

  process::ProcessGroup group(bench_log_dir("gateway", args->get("logs")));
  auto fast_url = start_fake(group, "fake-llm-instant", 0);
  if (!fast_url) return fail(fast_url.error().message);
  auto slow_url = start_fake(group, "fake-llm-slow", *slow_ms);
  if (!slow_url) return fail(slow_url.error().message);
  json routes = json::object();
  routes["planner"]["models"] = json::array({"openai:fake@" + *fast_url});
  routes["classifier"]["models"] = json::array({"openai:fake-slow@" + *slow_url});
  routes["robot_code"]["models"] = json::array({"builtin"});
  routes["vision"]["models"] = json::array();
  (*config)["routes"] = routes;
  (*config)["cache"]["enabled"] = false;
  (*config)["audit_log"] = (group.log_dir() / "audit.jsonl").string();
  const int workers = config->value("workers", 16);
  const auto gateway_config = group.log_dir() / "llm.json";
  std::ofstream(gateway_config) << config->dump(1) << "\n";

  const dds::ParticipantOptions options = bench_participant_options("gateway");
  auto gateway_child = group.start({"llm-gateway", process::executable_dir() / "comuros-llm-gateway",
                              {"--config", gateway_config.string()}, bench_child_env(options)});
  if (!gateway_child) return fail(gateway_child.error().message);
  dds::Participant participant(options);
  dds::Requester<LlmRequest, LlmReply> requester(participant, topics::kLlmRequest, topics::kLlmReply, "bench-gateway");
  if (!requester.wait_for_service(20s)) return fail("the gateway did not come up within 20 s (log " + gateway_child->log.string() + ")");

  const json messages = json::array({{{"role", "system"}, {"content", "You are a benchmark. Answer ok."}},
                                     {{"role", "user"}, {"content", "Say ok."}}});
  auto request_for = [&](const std::string& route) {
    LlmRequest request;
    request.route(route);
    request.messages_json(messages.dump());
    request.temperature(0.5);
    request.max_tokens(64);
    return request;
  };
  auto direct_call = [&]() -> Expected<double> {
    gateway::HttpRequest http;
    http.url = *fast_url + "/chat/completions";
    http.headers = {"Content-Type: application/json"};
    http.body = chat_body(messages).dump();
    const auto start = Clock::now();
    auto response = gateway::http_post(http);
    if (!response) return response.error();
    if (response->status != 200) return make_error(ErrorCode::kFailed, "fake provider answered HTTP " + std::to_string(response->status));
    return ms_since(start);
  };
  auto gateway_call = [&](const std::string& route, std::chrono::milliseconds timeout) -> Expected<double> {
    const auto start = Clock::now();
    auto reply = requester.call(request_for(route), timeout);
    if (!reply) return reply.error();
    if (!reply->ok()) return make_error(ErrorCode::kFailed, "the gateway answered an error: " + reply->error());
    return ms_since(start);
  };

  // Warm-up: connections, the provider's remembered output mode, page cache.
  for (int i = 0; i < 5; ++i) {
    if (auto warm = direct_call(); !warm) return fail("direct call: " + warm.error().message);
    if (auto warm = gateway_call("planner", 10s); !warm) return fail("gateway call: " + warm.error().message);
  }
  std::vector<double> direct, through;
  for (int i = 0; i < *runs; ++i) {  // interleaved, so load changes hit both alike
    auto d = direct_call();
    if (!d) return fail("direct call: " + d.error().message);
    direct.push_back(*d);
    auto g = gateway_call("planner", 10s);
    if (!g) return fail("gateway call: " + g.error().message);
    through.push_back(*g);
  }
  std::vector<double> added;
  for (size_t i = 0; i < direct.size(); ++i) added.push_back(through[i] - direct[i]);

  // One slow request alone, then C at once.
  auto single = gateway_call("classifier", 30s);
  if (!single) return fail("slow call: " + single.error().message);
  std::vector<double> each(static_cast<size_t>(*concurrency), 0.0);
  std::vector<std::string> errors(static_cast<size_t>(*concurrency));
  const auto burst_start = Clock::now();
  {
    std::vector<std::thread> threads;
    for (int i = 0; i < *concurrency; ++i) {
      threads.emplace_back([&, i] {
        auto took = gateway_call("classifier", 60s);
        if (took) each[static_cast<size_t>(i)] = *took;
        else errors[static_cast<size_t>(i)] = took.error().message;
      });
    }
    for (std::thread& thread : threads) thread.join();
  }
  const double burst_ms = ms_since(burst_start);
  for (const std::string& error : errors) {
    if (!error.empty()) return fail("concurrent slow call: " + error);
  }
  group.stop();

  const bench::Summary direct_s = bench::summarize(direct), through_s = bench::summarize(through),
                       added_s = bench::summarize(added), each_s = bench::summarize(each);
  const double ratio = burst_ms / *single;
  const json result = {
      {"benchmark", "gateway"},
      {"machine", bench::to_json(machine)},
      {"runs", *runs},
      {"gateway_workers", workers},
      {"direct_http_ms", bench::to_json(direct_s)},
      {"through_gateway_ms", bench::to_json(through_s)},
      {"added_ms", bench::to_json(added_s)},
      {"concurrent",
       {{"requests", *concurrency},
        {"provider_delay_ms", *slow_ms},
        {"single_request_ms", *single},
        {"wall_ms", burst_ms},
        {"per_request_ms", bench::to_json(each_s)},
        {"wall_over_single", ratio},
        {"requests_per_s", *concurrency / (burst_ms / 1000.0)}}}};
  bench::Table table({"measure", "p50 ms", "p99 ms", "iqr ms", "n"});
  table.add({"direct HTTP to fake", bench::fixed(direct_s.p50, 3), bench::fixed(direct_s.p99, 3), bench::fixed(direct_s.iqr, 3),
             std::to_string(direct_s.n)});
  table.add({"through DDS + gateway", bench::fixed(through_s.p50, 3), bench::fixed(through_s.p99, 3),
             bench::fixed(through_s.iqr, 3), std::to_string(through_s.n)});
  table.add({"added by the gateway", bench::fixed(added_s.p50, 3), bench::fixed(added_s.p99, 3), bench::fixed(added_s.iqr, 3),
             std::to_string(added_s.n)});
  const std::string text = "gateway overhead; " + bench::describe(machine) + "\n" + table.render() + std::to_string(*concurrency) +
                           " concurrent requests of " + std::to_string(*slow_ms) + " ms (gateway workers " +
                           std::to_string(workers) + "): wall " + bench::fixed(burst_ms, 1) + " ms, one alone " +
                           bench::fixed(*single, 1) + " ms, ratio " + bench::fixed(ratio, 2) + " (about 1 = parallel)\n";
  return emit_result("gateway", result, text, args->get("json"));
}

const bool registered = register_benchmark(
    "gateway", {kUsage, "latency the LLM gateway adds over a direct HTTP call, and concurrent slow requests", bench_gateway});

}  // namespace
}  // namespace comuros::cli
