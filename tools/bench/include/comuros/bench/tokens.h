// The token estimator of the prompt benchmark, used for both sides of every
// comparison: ceil(characters / 4), the usual rule of thumb for English text
// with GPT-style BPE tokenizers. The gateway has no tokenizer of its own (it
// reports the provider's counts), so this is an estimate, not a count.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace comuros::bench {

std::size_t estimate_tokens(const std::string& text);
// Sum over an OpenAI-style message array of the estimate of each content string.
std::size_t estimate_message_tokens(const nlohmann::json& messages);
// Characters of every message content.
std::size_t message_chars(const nlohmann::json& messages);

}  // namespace comuros::bench
