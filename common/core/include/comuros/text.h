// Small string helpers used across the project.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace comuros::text {

std::vector<std::string> split(std::string_view text, char separator);
std::string trim(std::string_view text);
std::string lower(std::string_view text);
std::string join(const std::vector<std::string>& items, std::string_view separator);
bool starts_with(std::string_view text, std::string_view prefix);
// Length of the well-formed UTF-8 sequence starting at text[i], or 0 when it is
// not one (bad lead or continuation byte, truncated, overlong, surrogate, > U+10FFFF).
std::size_t utf8_sequence_length(std::string_view text, std::size_t i);
bool valid_utf8(std::string_view text);
// One or more letters, digits, '_' and '-' (ASCII): a name that can be part of
// a DDS topic name, a file name and a certificate subject (robot names).
bool topic_safe_name(std::string_view name);

}  // namespace comuros::text
