// What went wrong on the way to a gateway reply, in words for the chat: each
// model of the route's chain that failed (and why) and the HTTP retries,
// read from LlmReply.attempts_json / retries. The user sees when a plan came
// from a fallback model or after a stall, not only when planning fails.
#pragma once

#include <string>

#include "comuros/dds/types.h"

namespace comuros::task_manager {

// "" when the first model answered at once; else e.g. "openai:a@http://h/v1
// failed (timed out after 2.0 s); answered by openai:b@http://h2/v1".
std::string describe_model_trouble(const LlmReply& reply);

}  // namespace comuros::task_manager
