// The `.env` file docker-compose reads beside the compose file: KEY=VALUE
// lines for interpolation defaults (also the format of `env_file:`).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include "comuros/expected.h"

namespace comuros::launch {

// KEY=VALUE per line; blank lines and lines starting with # are skipped; an
// optional `export ` prefix is allowed; a value in matching single or double
// quotes is taken verbatim without them; an unquoted value ends at " #".
// `where` names the file in error messages.
Expected<std::map<std::string, std::string>> parse_dotenv(std::string_view text, const std::string& where);

// A missing file is an empty set of variables (docker-compose behaves the same);
// an unreadable or malformed one is an error.
Expected<std::map<std::string, std::string>> read_dotenv(const std::filesystem::path& file, bool required);

// True for a valid variable name: [A-Za-z_][A-Za-z0-9_]*.
bool valid_variable_name(std::string_view name);

}  // namespace comuros::launch
