// Vision requests: an image (e.g. a JPEG from perception::encode_jpeg) and a
// question as one OpenAI-style user message with text and image_url parts,
// which is what the gateway forwards (OpenAI-style) or converts (Ollama).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "comuros/expected.h"

namespace comuros::gateway {

std::string encode_base64(std::string_view bytes);

// {"role": "user", "content": [{"type": "text", ...}, {"type": "image_url",
// "image_url": {"url": "data:MIME;base64,..."}}]}
nlohmann::json vision_message(const std::string& question, std::string_view image_bytes, const std::string& mime);

// Reads a JPEG or PNG file (recognised by its first bytes).
Expected<nlohmann::json> vision_message_from_file(const std::string& question, const std::filesystem::path& image);

}  // namespace comuros::gateway
