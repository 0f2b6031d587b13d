// The variables a compose file is interpolated with, in docker-compose's order
// of precedence: the caller's environment over the `.env` file beside the
// compose file; `comuros launch --env K=V` overrides both.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "comuros/expected.h"

namespace comuros::launch {

class Variables {
 public:
  // Reads `<dir of compose_file>/.env` (if present) and the process environment.
  static Expected<Variables> for_compose_file(const std::filesystem::path& compose_file,
                                              std::map<std::string, std::string> overrides);
  // Only the given values (tests).
  static Variables fixed(std::map<std::string, std::string> values);

  std::optional<std::string> get(const std::string& name) const;
  // What `--env` set: the launcher also exports these to every child.
  const std::map<std::string, std::string>& overrides() const { return overrides_; }

 private:
  std::map<std::string, std::string> dotenv_;
  std::map<std::string, std::string> overrides_;
  bool use_process_environment_ = false;
};

}  // namespace comuros::launch
