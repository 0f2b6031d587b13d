#include "comuros/task_manager/model_trouble.h"

#include <nlohmann/json.hpp>

namespace comuros::task_manager {

using nlohmann::json;

std::string describe_model_trouble(const LlmReply& reply) {
  const json attempts = json::parse(reply.attempts_json().empty() ? "[]" : reply.attempts_json(), nullptr, false);
  std::string failed;
  std::string answered;
  if (attempts.is_array()) {
    for (const json& attempt : attempts) {
      if (!attempt.is_object()) continue;
      const std::string model = attempt.value("model", std::string("a model"));
      if (!attempt.value("ok", false)) {
        failed += (failed.empty() ? "" : "; ") + model + " failed (" + attempt.value("error", std::string("no reason given")) + ")";
        continue;
      }
      std::string retried;
      for (const json& error : attempt.value("retried", json::array())) {
        retried += (retried.empty() ? "" : "; ") + (error.is_string() ? error.get<std::string>() : error.dump());
      }
      if (!retried.empty()) answered = model + " answered after retrying (" + retried + ")";
      else if (!failed.empty()) answered = "answered by " + model;
    }
  }
  if (failed.empty()) {
    if (!answered.empty()) return answered;
    // Retries without recorded reasons (an older gateway).
    return reply.retries() > 0 ? std::to_string(reply.retries()) + " HTTP request(s) to " + reply.provider() + " were retried" : "";
  }
  return answered.empty() ? failed : failed + "; " + answered;
}

}  // namespace comuros::task_manager
