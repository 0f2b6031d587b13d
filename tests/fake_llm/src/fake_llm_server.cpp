#include "comuros/fake_llm/fake_llm_server.h"

#include <httplib.h>

#include <cmath>

#include "comuros/json_file.h"

namespace comuros::fake_llm {

using nlohmann::json;

struct FakeLlmServer::Impl {
  httplib::Server server;
};

namespace {

double now_unix_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

uint32_t tokens_of(const std::string& text) { return static_cast<uint32_t>(text.size() / 4 + 1); }

uint32_t prompt_tokens(const json& body) {
  std::string all;
  for (const json& message : body.value("messages", json::array())) {
    if (message.contains("content")) all += message["content"].is_string() ? message["content"].get<std::string>()
                                                                             : message["content"].dump();
  }
  return tokens_of(all);
}

std::string retry_after_text(double seconds) {
  if (std::floor(seconds) == seconds) return std::to_string(static_cast<long>(seconds));
  return std::to_string(seconds);
}

const char* fault_name(Fault fault) {
  switch (fault) {
    case Fault::kNone: return "none";
    case Fault::kStatus: return "status";
    case Fault::kDrop: return "drop";
    case Fault::kMalformed: return "malformed";
    case Fault::kTruncated: return "truncated";
    case Fault::kRefusal: return "refusal";
  }
  return "none";
}

// Headers and a declared length, then the connection closes with no body.
void drop(httplib::Response& response) {
  response.set_content_provider(
      1000, "application/json", [](size_t, size_t, httplib::DataSink&) { return false; });
}

}  // namespace

Expected<Step> Step::from_json(const json& node, const std::string& where) {
  if (!node.is_object()) return make_error(ErrorCode::kInvalidArgument, where + ": a step is an object");
  Step step;
  const std::string fault = node.value("fault", "none");
  bool known = false;
  for (Fault candidate : {Fault::kNone, Fault::kStatus, Fault::kDrop, Fault::kMalformed, Fault::kTruncated, Fault::kRefusal}) {
    if (fault == fault_name(candidate)) {
      step.fault = candidate;
      known = true;
    }
  }
  if (!known) {
    return make_error(ErrorCode::kInvalidArgument,
                      where + ".fault: '" + fault + "' (use none, status, drop, malformed, truncated or refusal)");
  }
  try {
    step.content = node.value("content", step.content);
    step.delay_ms = node.value("delay_ms", step.delay_ms);
    step.status = node.value("status", step.status);
    step.error_message = node.value("error_message", step.error_message);
    if (node.contains("retry_after_s")) step.retry_after_s = node["retry_after_s"].get<double>();
    step.echo_authorization = node.value("echo_authorization", false);
    step.refusal = node.value("refusal", step.refusal);
  } catch (const json::exception& error) {
    return make_error(ErrorCode::kInvalidArgument, where + ": " + error.what());
  }
  return step;
}

FakeLlmServer::FakeLlmServer(Options options) : impl_(std::make_unique<Impl>()), options_(std::move(options)) {
  httplib::Server& server = impl_->server;
  server.new_task_queue = [] { return new httplib::ThreadPool(32); };

  const auto openai = [this](const httplib::Request& request, httplib::Response& response) {
    const RecordedRequest seen = record(request.path, request.get_header_value("Authorization"), request.body);
    const json& body = seen.body;
    if (!body.is_object()) {
      response.status = 400;
      response.set_content(R"({"error": {"message": "We could not parse the JSON body of your request.", "type": "invalid_request_error", "param": null, "code": null}})",
                           "application/json");
      return;
    }
    if (body.contains("response_format")) {
      const std::string type = body["response_format"].value("type", "");
      std::lock_guard<std::mutex> lock(mutex_);
      if (options_.rejected_formats.count(type) > 0) {
        response.status = 400;
        response.set_content(json{{"error", {{"message", "Invalid parameter: 'response_format' of type '" + type +
                                                             "' is not supported with this model."},
                                             {"type", "invalid_request_error"},
                                             {"param", "response_format"},
                                             {"code", nullptr}}}}
                                 .dump(),
                             "application/json");
        return;
      }
    }
    const Step step = next_step(seen);
    if (!pause(step.delay_ms)) return drop(response);
    const std::string model = body.value("model", "fake");
    json message{{"role", "assistant"}, {"content", step.content}, {"refusal", nullptr}};
    std::string finish = "stop";
    switch (step.fault) {
      case Fault::kStatus: {
        std::string text = step.error_message;
        if (step.echo_authorization) text += " (you sent: " + seen.authorization + ")";
        response.status = step.status;
        if (step.retry_after_s) response.set_header("Retry-After", retry_after_text(*step.retry_after_s));
        response.set_content(json{{"error", {{"message", text}, {"type", "fake_error"}, {"param", nullptr}, {"code", step.status}}}}.dump(),
                             "application/json");
        return;
      }
      case Fault::kDrop: return drop(response);
      case Fault::kMalformed:
        response.set_content(R"({"id": "chatcmpl-fake", "object": "chat.completion", "choices": [{"index": 0, "mess)",
                             "application/json");
        return;
      case Fault::kTruncated:
        message["content"] = step.content.substr(0, step.content.size() / 2);
        finish = "length";
        break;
      case Fault::kRefusal:
        message["content"] = nullptr;
        message["refusal"] = step.refusal;
        break;
      case Fault::kNone: break;
    }
    const uint32_t prompt = prompt_tokens(body);
    const uint32_t completion = tokens_of(message["content"].is_string() ? message["content"].get<std::string>() : "");
    const json reply{{"id", "chatcmpl-fake-" + std::to_string(request_count())},
                     {"object", "chat.completion"},
                     {"created", static_cast<long>(now_unix_s())},
                     {"model", model},
                     {"choices", json::array({{{"index", 0}, {"message", message}, {"logprobs", nullptr}, {"finish_reason", finish}}})},
                     {"usage", {{"prompt_tokens", prompt}, {"completion_tokens", completion}, {"total_tokens", prompt + completion}}}};
    response.set_content(reply.dump(), "application/json");
  };
  server.Post("/v1/chat/completions", openai);
  server.Post("/chat/completions", openai);

  server.Post("/api/chat", [this](const httplib::Request& request, httplib::Response& response) {
    const RecordedRequest seen = record(request.path, request.get_header_value("Authorization"), request.body);
    const json& body = seen.body;
    if (!body.is_object()) {
      response.status = 400;
      response.set_content(R"({"error": "invalid character 'x' looking for beginning of value"})", "application/json");
      return;
    }
    if (body.contains("format")) {
      const std::string kind = body["format"].is_object() ? "schema" : body["format"].get<std::string>();
      std::lock_guard<std::mutex> lock(mutex_);
      if (options_.rejected_formats.count(kind) > 0) {
        response.status = 400;
        response.set_content(json{{"error", "invalid format: " + kind + " is not supported by this server"}}.dump(),
                             "application/json");
        return;
      }
    }
    const Step step = next_step(seen);
    if (!pause(step.delay_ms)) return drop(response);
    const std::string model = body.value("model", "fake");
    if (step.fault == Fault::kStatus) {
      std::string text = step.error_message;
      if (step.echo_authorization) text += " (you sent: " + seen.authorization + ")";
      response.status = step.status;
      if (step.retry_after_s) response.set_header("Retry-After", retry_after_text(*step.retry_after_s));
      response.set_content(json{{"error", text}}.dump(), "application/json");
      return;
    }
    if (step.fault == Fault::kMalformed) {
      response.set_content("{\"model\": \"" + model + "\", \"message\": {\"role\": \"assis\n", "application/x-ndjson");
      return;
    }
    std::string content = step.fault == Fault::kTruncated ? step.content.substr(0, step.content.size() / 2) : step.content;
    const std::string reason = step.fault == Fault::kTruncated ? "length" : "stop";
    const json last{{"model", model},
                    {"created_at", "2024-01-01T00:00:00Z"},
                    {"message", {{"role", "assistant"}, {"content", ""}}},
                    {"done", true},
                    {"done_reason", reason},
                    {"total_duration", 1000000},
                    {"prompt_eval_count", prompt_tokens(body)},
                    {"eval_count", tokens_of(content)}};
    if (!body.value("stream", true)) {
      json whole = last;
      whole["message"]["content"] = content;
      response.set_content(whole.dump(), "application/json");
      return;
    }
    std::vector<std::string> lines;
    const size_t pieces = static_cast<size_t>(std::max(1, options_.stream_pieces));
    const size_t size = (content.size() + pieces - 1) / pieces;
    for (size_t at = 0; at < content.size(); at += std::max<size_t>(size, 1)) {
      lines.push_back(json{{"model", model},
                           {"created_at", "2024-01-01T00:00:00Z"},
                           {"message", {{"role", "assistant"}, {"content", content.substr(at, size)}}},
                           {"done", false}}
                          .dump() +
                      "\n");
    }
    const bool dropped = step.fault == Fault::kDrop;
    if (!dropped) lines.push_back(last.dump() + "\n");
    response.set_chunked_content_provider(
        "application/x-ndjson", [lines, dropped, index = size_t{0}](size_t, httplib::DataSink& sink) mutable {
          if (index < lines.size()) {
            sink.write(lines[index].data(), lines[index].size());
            ++index;
            return true;
          }
          if (dropped) return false;  // the connection closes without the final chunk
          sink.done();
          return true;
        });
  });

  port_ = server.bind_to_any_port("127.0.0.1");
  if (port_ <= 0) throw std::runtime_error("fake LLM server: cannot bind to 127.0.0.1");
  thread_ = std::thread([this] { impl_->server.listen_after_bind(); });
  while (!impl_->server.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

FakeLlmServer::~FakeLlmServer() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  impl_->server.stop();
  if (thread_.joinable()) thread_.join();
}

std::string FakeLlmServer::url() const { return "http://127.0.0.1:" + std::to_string(port_); }
std::string FakeLlmServer::openai_base() const { return url() + "/v1"; }

void FakeLlmServer::push(Step step) {
  std::lock_guard<std::mutex> lock(mutex_);
  script_.push_back(std::move(step));
}

void FakeLlmServer::script(const std::vector<Step>& steps) {
  for (const Step& step : steps) push(step);
}

void FakeLlmServer::set_fallback(Step step) {
  std::lock_guard<std::mutex> lock(mutex_);
  options_.fallback = std::move(step);
}

void FakeLlmServer::set_rejected_formats(std::set<std::string> formats) {
  std::lock_guard<std::mutex> lock(mutex_);
  options_.rejected_formats = std::move(formats);
}

void FakeLlmServer::set_responder(Responder responder) {
  std::lock_guard<std::mutex> lock(mutex_);
  responder_ = std::move(responder);
}

Step FakeLlmServer::next_step(const RecordedRequest& seen) {
  Responder responder;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    responder = responder_;
  }
  if (responder) {
    if (std::optional<Step> chosen = responder(seen)) return *chosen;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (script_.empty()) return options_.fallback;
  Step step = script_.front();
  script_.pop_front();
  return step;
}

RecordedRequest FakeLlmServer::record(const std::string& path, const std::string& authorization, const std::string& body) {
  RecordedRequest seen;
  seen.path = path;
  seen.authorization = authorization;
  seen.body = json::parse(body, nullptr, false);
  if (seen.body.is_discarded()) seen.body = body;
  seen.at_unix_s = now_unix_s();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    requests_.push_back(seen);
  }
  changed_.notify_all();
  return seen;
}

bool FakeLlmServer::pause(int delay_ms) {
  if (delay_ms <= 0) return true;
  std::unique_lock<std::mutex> lock(mutex_);
  return !changed_.wait_for(lock, std::chrono::milliseconds(delay_ms), [this] { return stopping_; });
}

std::vector<RecordedRequest> FakeLlmServer::requests() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return requests_;
}

size_t FakeLlmServer::request_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return requests_.size();
}

bool FakeLlmServer::wait_for_requests(size_t count, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return requests_.size() >= count; });
}

Expected<ServerScript> load_server_script(const std::string& file) {
  auto root = read_json_file(file);
  if (!root) return root.error();
  ServerScript script;
  try {
    for (const json& format : root->value("rejected_formats", json::array())) {
      script.options.rejected_formats.insert(format.get<std::string>());
    }
  } catch (const json::exception& error) {
    return make_error(ErrorCode::kInvalidArgument, file + ": rejected_formats: " + error.what());
  }
  if (root->contains("fallback")) {
    auto fallback = Step::from_json((*root)["fallback"], file + ": fallback");
    if (!fallback) return fallback.error();
    script.options.fallback = *fallback;
  }
  const json steps = root->value("script", json::array());
  for (size_t i = 0; i < steps.size(); ++i) {
    auto step = Step::from_json(steps[i], file + ": script[" + std::to_string(i) + "]");
    if (!step) return step.error();
    script.steps.push_back(*step);
  }
  return script;
}

}  // namespace comuros::fake_llm
