#include "comuros/launch/program.h"

#include <unistd.h>

#include <cstdlib>

#include "comuros/text.h"

namespace comuros::launch {

namespace {

bool executable(const std::filesystem::path& file) {
  std::error_code error;
  return std::filesystem::is_regular_file(file, error) && access(file.c_str(), X_OK) == 0;
}

}  // namespace

Expected<std::filesystem::path> resolve_program(const std::string& name, const std::filesystem::path& bin_dir) {
  if (name.empty()) return make_error(ErrorCode::kInvalidArgument, "the command is empty");
  if (name.find('/') != std::string::npos) {
    if (executable(name)) return std::filesystem::path(name);
    return make_error(ErrorCode::kNotFound, "'" + name + "' is not an executable file");
  }
  if (executable(bin_dir / name)) return bin_dir / name;
  const char* path = std::getenv("PATH");
  for (const std::string& dir : text::split(path == nullptr ? "" : path, ':')) {
    if (!dir.empty() && executable(std::filesystem::path(dir) / name)) return std::filesystem::path(dir) / name;
  }
  return make_error(ErrorCode::kNotFound, "'" + name + "' is neither in " + bin_dir.string() +
                                              " nor on PATH (is the project built? is the name spelled right?)");
}

}  // namespace comuros::launch
