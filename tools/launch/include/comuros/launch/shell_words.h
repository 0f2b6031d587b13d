// Splits a compose `command: "prog --flag 'two words'"` string into argv the
// way docker-compose does (POSIX shell quoting, no expansion).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "comuros/expected.h"

namespace comuros::launch {

// Words separated by blanks; '...' literal; "..." with \" \\ \$ \` escapes;
// a backslash outside quotes escapes the next character. Unclosed quotes are an error.
Expected<std::vector<std::string>> split_shell_words(std::string_view text);

}  // namespace comuros::launch
