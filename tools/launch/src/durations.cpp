#include "comuros/launch/durations.h"

#include <cctype>
#include <csignal>
#include <cstdlib>
#include <map>
#include <string>

namespace comuros::launch {

Expected<std::chrono::milliseconds> parse_duration(std::string_view text) {
  static const std::map<std::string, double, std::less<>> units{
      {"h", 3600e3}, {"m", 60e3}, {"s", 1e3}, {"ms", 1.0}, {"us", 1e-3}};
  const auto bad = [&] {
    return make_error(ErrorCode::kInvalidArgument,
                      "'" + std::string(text) + "' is not a duration (examples: 10s, 1m30s, 500ms)");
  };
  if (text.empty()) return bad();
  double total_ms = 0;
  size_t i = 0;
  while (i < text.size()) {
    const size_t number_start = i;
    while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) != 0 || text[i] == '.')) ++i;
    if (i == number_start) return bad();
    const double number = std::strtod(std::string(text.substr(number_start, i - number_start)).c_str(), nullptr);
    const size_t unit_start = i;
    while (i < text.size() && std::isalpha(static_cast<unsigned char>(text[i])) != 0) ++i;
    const auto unit = units.find(text.substr(unit_start, i - unit_start));
    if (unit == units.end()) return bad();
    total_ms += number * unit->second;
  }
  return std::chrono::milliseconds(static_cast<int64_t>(total_ms));
}

Expected<int> parse_signal(std::string_view text) {
  static const std::map<std::string, int, std::less<>> names{
      {"TERM", SIGTERM}, {"INT", SIGINT}, {"KILL", SIGKILL}, {"HUP", SIGHUP},
      {"QUIT", SIGQUIT}, {"USR1", SIGUSR1}, {"USR2", SIGUSR2}};
  std::string_view name = text;
  if (name.substr(0, 3) == "SIG") name.remove_prefix(3);
  if (const auto found = names.find(name); found != names.end()) return found->second;
  char* end = nullptr;
  const std::string copy(text);
  const long number = std::strtol(copy.c_str(), &end, 10);
  if (!copy.empty() && *end == '\0' && number > 0 && number < 32) return static_cast<int>(number);
  return make_error(ErrorCode::kInvalidArgument,
                    "'" + std::string(text) + "' is not a signal (SIGTERM, SIGINT, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGKILL)");
}

}  // namespace comuros::launch
