#include "comuros/chat/input.h"

#include "comuros/text.h"

namespace comuros::chat {

Expected<std::string> clean_text(const std::string& text) {
  std::string cleaned = text::trim(text);
  if (cleaned.empty()) return make_error(ErrorCode::kInvalidArgument, "the message is empty");
  if (cleaned.size() > kMaxTextBytes) {
    return make_error(ErrorCode::kInvalidArgument,
                      "the message is too long (" + std::to_string(cleaned.size()) + " bytes, at most " +
                          std::to_string(kMaxTextBytes) + ")");
  }
  for (size_t i = 0; i < cleaned.size();) {
    const size_t length = text::utf8_sequence_length(cleaned, i);
    if (length == 0) return make_error(ErrorCode::kInvalidArgument, "the message is not valid UTF-8");
    const unsigned char c = static_cast<unsigned char>(cleaned[i]);
    if (length == 1 && (c < 0x20 || c == 0x7f) && c != '\n' && c != '\t') {
      return make_error(ErrorCode::kInvalidArgument, "the message contains control characters");
    }
    i += length;
  }
  return cleaned;
}

Expected<std::string> clean_name(const std::string& name, const std::string& fallback, const std::string& what) {
  if (name.empty()) return fallback;
  if (name.size() > kMaxNameBytes) return make_error(ErrorCode::kInvalidArgument, what + " is too long");
  for (char c : name) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '.' || c == ':' || c == '-';
    if (!ok) return make_error(ErrorCode::kInvalidArgument, what + " '" + name + "' may only use A-Z a-z 0-9 _ . : -");
  }
  return name;
}

}  // namespace comuros::chat
