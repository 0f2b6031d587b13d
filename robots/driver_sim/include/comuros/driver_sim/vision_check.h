// A question about a camera frame for a vision-language model, through the LLM
// gateway's vision route: for scenes a colour detector cannot judge on its own
// (did the ball land inside the box, or on its rim?). The answer is structured:
// yes, no or unsure, with the model's reason.
#pragma once

#include <chrono>
#include <string>

#include <opencv2/core.hpp>

#include "comuros/dds/types.h"
#include "comuros/expected.h"

namespace comuros::driver_sim {

struct VisionVerdict {
  enum class Answer { kYes, kNo, kUnsure };
  Answer answer = Answer::kUnsure;
  std::string reason;
  std::string model;  // who answered (provider:model), for the chat
};

class VisionPort {
 public:
  virtual ~VisionPort() = default;
  virtual Expected<VisionVerdict> ask(const std::string& question, const cv::Mat& frame) = 0;
};

// The gateway request: route "vision", a system message, one user message with the
// question and the frame as a JPEG data URL, and the verdict's JSON schema.
Expected<LlmRequest> make_vision_request(const std::string& question, const cv::Mat& frame);
// The verdict from the gateway's reply; an error for a failed request or an answer
// that is not the schema's (the model's words are quoted, cut to 200 characters).
Expected<VisionVerdict> read_vision_reply(const LlmReply& reply);

}  // namespace comuros::driver_sim
