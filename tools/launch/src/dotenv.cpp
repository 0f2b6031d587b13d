#include "comuros/launch/dotenv.h"

#include <cctype>
#include <fstream>
#include <sstream>


namespace comuros::launch {

bool valid_variable_name(std::string_view name) {
  if (name.empty() || (std::isalpha(static_cast<unsigned char>(name[0])) == 0 && name[0] != '_')) return false;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_') return false;
  }
  return true;
}

namespace {

std::string_view trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())) != 0) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())) != 0) text.remove_suffix(1);
  return text;
}

}  // namespace

Expected<std::map<std::string, std::string>> parse_dotenv(std::string_view text, const std::string& where) {
  std::map<std::string, std::string> variables;
  size_t line_number = 0;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    ++line_number;
    std::string_view line = trim(text.substr(start, end - start));
    start = end + 1;
    if (line.empty() || line.front() == '#') continue;
    if (line.substr(0, 7) == "export ") line = trim(line.substr(7));
    const size_t eq = line.find('=');
    const std::string at = where + ":" + std::to_string(line_number) + ": ";
    if (eq == std::string_view::npos) {
      return make_error(ErrorCode::kInvalidArgument, at + "'" + std::string(line) + "' is not KEY=VALUE");
    }
    const std::string_view key = trim(line.substr(0, eq));
    if (!valid_variable_name(key)) {
      return make_error(ErrorCode::kInvalidArgument,
                        at + "'" + std::string(key) + "' is not a variable name (letters, digits, _; not starting with a digit)");
    }
    std::string_view value = trim(line.substr(eq + 1));
    if (!value.empty() && (value.front() == '"' || value.front() == '\'')) {
      const char quote = value.front();
      const size_t close = value.find(quote, 1);
      if (close == std::string_view::npos) {
        return make_error(ErrorCode::kInvalidArgument, at + "value of " + std::string(key) + " has no closing " + quote);
      }
      value = value.substr(1, close - 1);
    } else if (const size_t comment = value.find(" #"); comment != std::string_view::npos) {
      value = trim(value.substr(0, comment));
    }
    variables[std::string(key)] = std::string(value);
  }
  return variables;
}

Expected<std::map<std::string, std::string>> read_dotenv(const std::filesystem::path& file, bool required) {
  std::error_code error;
  if (!std::filesystem::exists(file, error)) {
    if (!required) return std::map<std::string, std::string>{};
    return make_error(ErrorCode::kNotFound, file.string() + ": no such file");
  }
  std::ifstream in(file);
  if (!in) return make_error(ErrorCode::kFailed, file.string() + ": cannot read it");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_dotenv(buffer.str(), file.string());
}

}  // namespace comuros::launch
