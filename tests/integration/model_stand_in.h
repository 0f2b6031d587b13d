// A stand-in for a real LLM behind the fake provider, for whole missions:
// each HTTP request the fake provider gets is matched to the LlmRequest that
// crossed DDS (the gateway sends the caller's messages, possibly with schema
// instructions or repair turns added), and answered with what the builtin
// model makes of that request's context: a valid plan, program or
// classification. Injections replace chosen answers with a fault (garbage,
// a cut-off reply, a plan naming a robot that does not exist, ...), each
// once, so the rest of the mission gets correct answers.
#pragma once

#include <chrono>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "comuros/fake_llm/fake_llm_server.h"
#include "comuros/gateway/builtin_provider.h"
#include "demo_run.h"

namespace comuros::testing {

class ModelStandIn {
 public:
  struct Injection {
    std::string name;   // for messages
    std::string route;  // planner | classifier | robot_code
    // Whether this request (its DDS context) gets the fault; once only. Empty: the first of the route.
    std::function<bool(const nlohmann::json& context)> when;
    // The faulty answer, from the valid one.
    std::function<fake_llm::Step(const std::string& valid)> make;
  };
  struct Answered {
    std::string route;
    std::string injection;  // "" = the valid answer
    nlohmann::json messages;
  };

  explicit ModelStandIn(DemoRun& demo) : demo_(demo) {}

  void inject(Injection injection) {
    std::lock_guard<std::mutex> lock(mutex_);
    injections_.push_back({std::move(injection), false});
  }
  void attach(fake_llm::FakeLlmServer& server) {
    server.set_responder([this](const fake_llm::RecordedRequest& seen) -> std::optional<fake_llm::Step> {
      try {
        return answer(seen);
      } catch (const std::exception& error) {  // a bug here must show in the gateway's error, not as a bare 500
        fake_llm::Step step;
        step.fault = fake_llm::Fault::kStatus;
        step.status = 500;
        step.error_message = std::string("model stand-in failed: ") + error.what();
        return step;
      }
    });
  }

  std::vector<Answered> answered() {
    std::lock_guard<std::mutex> lock(mutex_);
    return answered_;
  }
  std::vector<std::string> unused_injections() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> out;
    for (const auto& [injection, used] : injections_) {
      if (!used) out.push_back(injection.name);
    }
    return out;
  }
  // HTTP requests of a route whose messages contain `text` (e.g. a re-ask).
  size_t requests_containing(const std::string& route, const std::string& text) {
    size_t count = 0;
    for (const Answered& a : answered()) {
      if (a.route == route && a.messages.dump().find(text) != std::string::npos) ++count;
    }
    return count;
  }

 private:
  // `part` appears in `whole` in order (other messages may come between).
  static bool contains_in_order(const nlohmann::json& whole, const nlohmann::json& part) {
    size_t at = 0;
    for (const nlohmann::json& message : whole) {
      if (at < part.size() && message == part[at]) ++at;
    }
    return at == part.size();
  }

  // The DDS request this HTTP body was made from: the one with the most
  // messages that all appear in the body (a re-ask repeats the first turns).
  std::optional<LlmRequest> match(const nlohmann::json& messages) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    do {
      std::optional<LlmRequest> best;
      size_t best_size = 0;
      for (const LlmRequest& request : demo_.llm_requests()) {
        const nlohmann::json sent = nlohmann::json::parse(request.messages_json(), nullptr, false);
        if (!sent.is_array() || sent.size() < best_size) continue;
        if (contains_in_order(messages, sent)) {
          best = request;
          best_size = sent.size();
        }
      }
      if (best) return best;
      // The gateway and this test read the request from DDS independently.
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } while (std::chrono::steady_clock::now() < until);
    return std::nullopt;
  }

  std::optional<fake_llm::Step> answer(const fake_llm::RecordedRequest& seen) {
    fake_llm::Step step;
    if (!seen.body.is_object() || !seen.body.contains("messages")) return std::nullopt;
    const nlohmann::json messages = seen.body["messages"];
    const auto request = match(messages);
    if (!request) {
      step.fault = fake_llm::Fault::kStatus;
      step.status = 500;
      step.error_message = "model stand-in: no LlmRequest on DDS matches these messages";
      return step;
    }
    gateway::CompletionRequest completion_request;
    completion_request.route = request->route();
    completion_request.context = nlohmann::json::parse(request->context_json(), nullptr, false);
    auto valid = gateway::BuiltinProvider().complete(completion_request);
    if (!valid) {
      step.fault = fake_llm::Fault::kStatus;
      step.status = 500;
      step.error_message = "model stand-in: the builtin model has no answer: " + valid.error().message;
      return step;
    }
    step.content = valid->content;
    std::lock_guard<std::mutex> lock(mutex_);
    Answered record{request->route(), "", messages};
    for (auto& [injection, used] : injections_) {
      if (used || injection.route != request->route() || (injection.when && !injection.when(completion_request.context))) continue;
      used = true;
      step = injection.make(valid->content);
      record.injection = injection.name;
      break;
    }
    answered_.push_back(std::move(record));
    return step;
  }

  DemoRun& demo_;
  std::mutex mutex_;
  std::vector<std::pair<Injection, bool>> injections_;
  std::vector<Answered> answered_;
};

}  // namespace comuros::testing
