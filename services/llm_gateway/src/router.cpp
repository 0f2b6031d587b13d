#include "comuros/gateway/router.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "comuros/clock.h"
#include "comuros/errors.h"
#include "comuros/gateway/json_schema.h"
#include "comuros/gateway/secrets.h"

namespace comuros::gateway {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

Router::Router(GatewayConfig config, ProviderFactory factory)
    : config_(std::move(config)),
      factory_(std::move(factory)),
      cooldown_(config_.cooldown),
      cache_(config_.cache),
      accounting_(config_.prices) {
  if (!config_.audit_log.empty()) {
    auto opened = AuditLog::open(config_.audit_log);
    if (!opened) throw ConfigError(opened.error().message);
    audit_ = std::move(*opened);
  }
}

Expected<std::shared_ptr<Provider>> Router::provider(const ModelSpec& spec) {
  std::lock_guard<std::mutex> lock(providers_mutex_);
  const std::string key = spec.to_string();
  if (auto found = providers_.find(key); found != providers_.end()) return found->second;
  auto created = factory_(spec);
  if (created) providers_[key] = *created;
  return created;
}

namespace {

// Work stops a little before the caller's deadline so the failure reply
// still reaches it in time.
Clock::time_point working_deadline(double deadline_unix_s, Clock::time_point now) {
  const double remaining = deadline_unix_s > 0.0 ? deadline_unix_s - wall_now_s() : 600.0;
  const double margin = std::clamp(remaining * 0.05, 0.05, 0.5);
  return now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(remaining - margin));
}

void add(std::string& errors, const std::string& error) { errors += (errors.empty() ? "" : "; ") + error; }

}  // namespace

LlmReply Router::handle(const LlmRequest& request) {
  const auto started = Clock::now();
  LlmReply reply;
  reply.ok(false);
  const std::string& route = request.route();
  const std::string& caller = request.header().client_id();
  json attempts = json::array();
  Trace trace;
  Completion completion;
  std::string used_spec;
  json messages = json::array();
  json schema;

  const auto finish = [&](const std::string& error) -> LlmReply {
    const double latency = std::chrono::duration<double>(Clock::now() - started).count();
    reply.latency_s(latency);
    reply.retries(trace.retries);
    reply.attempts_json(redact(attempts.dump()));
    if (!reply.ok()) reply.error(redact(error));
    accounting_.record(route, caller, reply.ok(), reply.cached(), reply.prompt_tokens(), reply.completion_tokens(),
                       reply.cost_usd());
    if (reply.ok()) {
      const UsageTotals totals = accounting_.route(route);
      spdlog::info("{} for {}: {} in {:.2f} s, {}+{} tokens, ${:.4f}{} (route: {} requests, ${:.4f})", route, caller,
                   used_spec, latency, reply.prompt_tokens(), reply.completion_tokens(), reply.cost_usd(),
                   reply.cached() ? ", cached" : "", totals.requests, totals.cost_usd);
    } else {
      spdlog::warn("{} for {} failed after {:.2f} s: {}", route, caller, latency, reply.error());
    }
    if (audit_) {
      audit_->write({{"t", wall_now_s()},
                     {"route", route},
                     {"caller", caller},
                     {"request_id", request.header().request_id()},
                     {"ok", reply.ok()},
                     {"error", reply.error()},
                     {"model_spec", used_spec},
                     {"provider", reply.provider()},
                     {"model", reply.model()},
                     {"latency_s", latency},
                     {"prompt_tokens", reply.prompt_tokens()},
                     {"completion_tokens", reply.completion_tokens()},
                     {"cost_usd", reply.cost_usd()},
                     {"retries", reply.retries()},
                     {"cached", reply.cached()},
                     {"temperature", request.temperature()},
                     {"max_tokens", request.max_tokens()},
                     {"schema", schema},
                     {"messages", summarize_images(messages)},
                     {"reply", reply.content()},
                     {"attempts", attempts},
                     {"exchanges", trace.exchanges},
                     {"totals", {{"route", accounting_.route(route).to_json()},
                                 {"caller", accounting_.caller(caller).to_json()}}}});
    }
    return reply;
  };

  const auto* chain = config_.routes.chain(route);
  if (chain == nullptr || chain->empty()) {
    return finish("route '" + route + "' has no models configured (see deploy/llm.json)");
  }
  CompletionRequest work;
  work.route = route;
  work.caller = caller;
  work.schema_json = request.schema_json();
  work.temperature = request.temperature();
  work.max_tokens = request.max_tokens();
  work.deadline = working_deadline(request.header().deadline_unix_s(), started);
  work.cancel = &cancelled_;
  work.trace = &trace;
  try {
    if (!request.messages_json().empty()) messages = json::parse(request.messages_json());
    if (!request.context_json().empty()) work.context = json::parse(request.context_json());
  } catch (const json::exception& error) {
    return finish(std::string("request is not valid JSON (messages_json/context_json): ") + error.what());
  }
  if (!messages.is_array()) return finish("messages_json must be a JSON array of {role, content} messages");
  work.messages = messages;
  if (!work.schema_json.empty()) {
    schema = json::parse(work.schema_json, nullptr, false);
    if (schema.is_discarded()) {
      schema = nullptr;
      return finish("schema_json is not valid JSON");
    }
    if (Status supported = check_schema(schema); !supported) return finish("schema_json: " + supported.error().message);
  }

  std::string errors;
  for (const ModelSpec& spec : *chain) {
    const std::string key = spec.to_string();
    if (cancelled_) {
      add(errors, "the gateway is stopping");
      break;
    }
    if (Clock::now() >= work.deadline) {
      add(errors, "the caller's deadline passed before " + key + " could be tried");
      break;
    }
    if (auto cooling = cooldown_.remaining_s(key, Clock::now())) {
      const std::string why = key + ": skipped, cooling down for " + std::to_string(static_cast<int>(*cooling + 0.5)) +
                              " s after repeated failures (last: " + cooldown_.last_error(key) + ")";
      attempts.push_back({{"model", key}, {"ok", false}, {"skipped", "cooldown"}, {"error", why}});
      add(errors, why);
      continue;
    }
    auto chosen = provider(spec);
    if (!chosen) {
      attempts.push_back({{"model", key}, {"ok", false}, {"error", chosen.error().message}});
      add(errors, chosen.error().message);
      continue;
    }
    const bool cacheable = spec.provider != "builtin" && cache_.applies_to(work);
    const std::string cache_key = cacheable ? ResponseCache::key(key, work) : "";
    if (cacheable) {
      if (auto hit = cache_.get(cache_key, Clock::now())) {
        completion = *hit;
        completion.prompt_tokens = 0;  // nothing was spent on this request
        completion.completion_tokens = 0;
        reply.cached(true);
        used_spec = key;
        attempts.push_back({{"model", key}, {"ok", true}, {"cached", true}});
        break;
      }
    }
    const auto attempt_started = Clock::now();
    const size_t exchanges_before = trace.exchanges.size();
    auto answered = (*chosen)->complete(work);
    const double seconds = std::chrono::duration<double>(Clock::now() - attempt_started).count();
    if (!answered) {
      const Error& error = answered.error();
      if (error.code == ErrorCode::kUnavailable || error.code == ErrorCode::kTimeout) {
        cooldown_.failure(key, error.message, Clock::now());
      }
      attempts.push_back({{"model", key}, {"ok", false}, {"latency_s", seconds}, {"error", redact(error.message)}});
      add(errors, spec.provider == "builtin" ? key + ": " + error.message : error.message);
      spdlog::warn("route {}: {} failed: {}", route, key, redact(error.message));
      continue;
    }
    cooldown_.success(key);
    completion = std::move(*answered);
    if (cacheable) cache_.put(cache_key, completion, Clock::now());
    used_spec = key;
    // What this model got wrong before it answered (timeouts, drops, bad
    // bodies): the caller can tell the user why the answer was slow.
    json retried = json::array();
    for (size_t i = exchanges_before; i < trace.exchanges.size(); ++i) {
      const json& exchange = trace.exchanges[i];
      if (exchange.contains("error")) retried.push_back(exchange["error"]);
      else if (exchange.contains("schema_error")) retried.push_back("invalid reply: " + exchange["schema_error"].get<std::string>());
    }
    attempts.push_back({{"model", key},
                        {"ok", true},
                        {"latency_s", seconds},
                        {"finish_reason", completion.finish_reason},
                        {"retried", retried}});
    break;
  }
  if (used_spec.empty()) return finish("every model of route '" + route + "' failed: " + errors);
  reply.ok(true);
  reply.content(completion.content);
  reply.provider(completion.provider);
  reply.model(completion.model);
  reply.prompt_tokens(completion.prompt_tokens);
  reply.completion_tokens(completion.completion_tokens);
  const ModelSpec* configured = nullptr;
  for (const ModelSpec& spec : *chain) {
    if (spec.to_string() == used_spec) configured = &spec;
  }
  const double cost = configured != nullptr && config_.prices.count(configured->model) > 0
                          ? accounting_.cost(configured->model, completion.prompt_tokens, completion.completion_tokens)
                          : accounting_.cost(completion.model, completion.prompt_tokens, completion.completion_tokens);
  reply.cost_usd(cost);
  return finish("");
}

}  // namespace comuros::gateway
