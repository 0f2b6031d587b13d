#include "comuros/launch/variables.h"

#include <cstdlib>

#include "comuros/launch/dotenv.h"

namespace comuros::launch {

Expected<Variables> Variables::for_compose_file(const std::filesystem::path& compose_file,
                                                std::map<std::string, std::string> overrides) {
  auto dotenv = read_dotenv(compose_file.parent_path() / ".env", false);
  if (!dotenv) return dotenv.error();
  Variables variables;
  variables.dotenv_ = std::move(*dotenv);
  variables.overrides_ = std::move(overrides);
  variables.use_process_environment_ = true;
  return variables;
}

Variables Variables::fixed(std::map<std::string, std::string> values) {
  Variables variables;
  variables.overrides_ = std::move(values);
  return variables;
}

std::optional<std::string> Variables::get(const std::string& name) const {
  if (const auto found = overrides_.find(name); found != overrides_.end()) return found->second;
  if (use_process_environment_) {
    if (const char* value = std::getenv(name.c_str())) return std::string(value);
  }
  if (const auto found = dotenv_.find(name); found != dotenv_.end()) return found->second;
  return std::nullopt;
}

}  // namespace comuros::launch
