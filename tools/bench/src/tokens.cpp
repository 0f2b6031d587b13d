#include "comuros/bench/tokens.h"

namespace comuros::bench {

std::size_t estimate_tokens(const std::string& text) { return (text.size() + 3) / 4; }

std::size_t estimate_message_tokens(const nlohmann::json& messages) {
  std::size_t tokens = 0;
  for (const auto& message : messages) {
    if (message.contains("content") && message["content"].is_string()) {
      tokens += estimate_tokens(message["content"].get<std::string>());
    }
  }
  return tokens;
}

std::size_t message_chars(const nlohmann::json& messages) {
  std::size_t chars = 0;
  for (const auto& message : messages) {
    if (message.contains("content") && message["content"].is_string()) chars += message["content"].get<std::string>().size();
  }
  return chars;
}

}  // namespace comuros::bench
