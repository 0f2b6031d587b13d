// A fake LLM provider for tests: real HTTP on 127.0.0.1 (ephemeral port)
// speaking OpenAI chat completions (POST /v1/chat/completions) and Ollama's
// native chat (POST /api/chat, NDJSON streaming). It answers from a script of
// steps (then a fallback step), records every request, and injects faults:
// delay, any HTTP status with Retry-After, dropped connection, malformed
// JSON, truncated (`length`) output, refusal, and 400 for output formats it
// is told not to support.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "comuros/expected.h"

namespace comuros::fake_llm {

enum class Fault {
  kNone,       // a normal reply with `content`
  kStatus,     // HTTP `status` with a provider-style error body (and Retry-After if set)
  kDrop,       // headers sent, then the connection is closed mid-body
  kMalformed,  // 200 with a body that is not valid JSON
  kTruncated,  // the first half of `content`, finish_reason / done_reason "length"
  kRefusal,    // OpenAI: content null and `refusal` set
};

struct Step {
  Fault fault = Fault::kNone;
  std::string content = "ok";
  int delay_ms = 0;                     // wait before answering
  int status = 500;                     // kStatus
  std::string error_message = "fake failure";
  std::optional<double> retry_after_s;  // kStatus: sent as Retry-After (whole seconds if integral)
  bool echo_authorization = false;      // kStatus: the error repeats the Authorization header (as some providers do)
  std::string refusal = "I can't help with that.";

  // {"fault": "none|status|drop|malformed|truncated|refusal", "content", "delay_ms", "status",
  //  "error_message", "retry_after_s", "echo_authorization", "refusal"}
  static Expected<Step> from_json(const nlohmann::json& node, const std::string& where);
};

struct Options {
  // Output formats answered with 400: "json_schema", "json_object" (OpenAI
  // response_format types) and "schema", "json" (Ollama `format`).
  std::set<std::string> rejected_formats;
  Step fallback;         // used when the script is empty
  int stream_pieces = 4;  // Ollama: content split over this many NDJSON lines
};

struct RecordedRequest {
  std::string path;
  std::string authorization;  // the Authorization header as received ("" if none)
  nlohmann::json body;        // the parsed body (a string if it was not JSON)
  double at_unix_s = 0.0;
};

// Decides the answer to one request from what was asked (e.g. a test that
// answers like a real model from the request's content and injects a fault
// into one chosen request); std::nullopt leaves it to the script. Called
// without the server's lock held, on the request's own thread, so it may block.
using Responder = std::function<std::optional<Step>(const RecordedRequest&)>;

class FakeLlmServer {
 public:
  explicit FakeLlmServer(Options options = {});
  ~FakeLlmServer();
  FakeLlmServer(const FakeLlmServer&) = delete;
  FakeLlmServer& operator=(const FakeLlmServer&) = delete;

  int port() const { return port_; }
  std::string url() const;          // http://127.0.0.1:PORT (Ollama base URL)
  std::string openai_base() const;  // url() + "/v1"

  void push(Step step);                // answered after the steps already queued
  void script(const std::vector<Step>& steps);
  void set_fallback(Step step);
  void set_rejected_formats(std::set<std::string> formats);
  void set_responder(Responder responder);  // consulted before the script

  std::vector<RecordedRequest> requests() const;
  size_t request_count() const;
  bool wait_for_requests(size_t count, std::chrono::milliseconds timeout) const;

 private:
  struct Impl;
  Step next_step(const RecordedRequest& seen);
  RecordedRequest record(const std::string& path, const std::string& authorization, const std::string& body);
  bool pause(int delay_ms);  // false if the server is stopping

  std::unique_ptr<Impl> impl_;
  int port_ = 0;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  Options options_;
  Responder responder_;
  std::deque<Step> script_;
  std::vector<RecordedRequest> requests_;
  bool stopping_ = false;
  std::thread thread_;
};

// {"rejected_formats": [...], "fallback": {step}, "script": [{step}, ...]}
struct ServerScript {
  Options options;
  std::vector<Step> steps;
};
Expected<ServerScript> load_server_script(const std::string& file);

}  // namespace comuros::fake_llm
