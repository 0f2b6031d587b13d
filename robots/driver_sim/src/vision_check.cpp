#include "comuros/driver_sim/vision_check.h"

#include <vector>

#include <nlohmann/json.hpp>

#include "comuros/gateway/vision.h"
#include "comuros/perception/image_files.h"

namespace comuros::driver_sim {

using nlohmann::json;

namespace {

const json& verdict_schema() {
  static const json schema = {
      {"type", "object"},
      {"properties",
       {{"answer", {{"type", "string"}, {"enum", {"yes", "no", "unsure"}}}}, {"reason", {{"type", "string"}}}}},
      {"required", {"answer", "reason"}},
      {"additionalProperties", false}};
  return schema;
}

constexpr const char* kSystem =
    "You check what a robot's camera sees. Answer only from the image. Reply with JSON: "
    "{\"answer\": \"yes\" | \"no\" | \"unsure\", \"reason\": \"what in the image shows it, in one sentence\"}.";

}  // namespace

Expected<LlmRequest> make_vision_request(const std::string& question, const cv::Mat& frame) {
  if (frame.empty()) return make_error(ErrorCode::kInvalidArgument, "the camera frame is empty");
  auto jpeg = perception::encode_jpeg(frame, 85);
  if (!jpeg) return make_error(jpeg.error().code, "the camera frame: " + jpeg.error().message);
  const std::string_view bytes(reinterpret_cast<const char*>(jpeg->data()), jpeg->size());
  const json messages = json::array({{{"role", "system"}, {"content", kSystem}},
                                     gateway::vision_message(question, bytes, "image/jpeg")});
  LlmRequest request;
  request.route("vision");
  request.messages_json(messages.dump());
  request.schema_json(verdict_schema().dump());
  request.context_json(json{{"question", question}}.dump());
  request.temperature(0.0);
  request.max_tokens(200);
  return request;
}

Expected<VisionVerdict> read_vision_reply(const LlmReply& reply) {
  if (!reply.ok()) {
    return make_error(ErrorCode::kUnavailable,
                      "the vision model did not answer: " + (reply.error().empty() ? std::string("no reason given") : reply.error()));
  }
  const std::string quoted = reply.content().substr(0, 200);
  const json parsed = json::parse(reply.content(), nullptr, false);
  if (!parsed.is_object() || !parsed.contains("answer") || !parsed["answer"].is_string()) {
    return make_error(ErrorCode::kInvalidArgument, "the vision model's answer is not {answer, reason}: " + quoted);
  }
  VisionVerdict verdict;
  const std::string answer = parsed["answer"].get<std::string>();
  if (answer == "yes") verdict.answer = VisionVerdict::Answer::kYes;
  else if (answer == "no") verdict.answer = VisionVerdict::Answer::kNo;
  else if (answer == "unsure") verdict.answer = VisionVerdict::Answer::kUnsure;
  else return make_error(ErrorCode::kInvalidArgument, "the vision model answered '" + answer.substr(0, 40) + "', not yes, no or unsure");
  if (parsed.contains("reason") && parsed["reason"].is_string()) verdict.reason = parsed["reason"].get<std::string>().substr(0, 300);
  verdict.model = reply.provider().empty() ? reply.model() : reply.provider() + ":" + reply.model();
  return verdict;
}

}  // namespace comuros::driver_sim
