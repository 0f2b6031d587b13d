// Fuzzes the scenario loader: the input is a scenario.json, written into a
// scratch folder next to a copy of the canonical robot config, and loaded as
// the services load it. An input starting with "#NAME\n" is loaded as
// variant NAME (the variant merge is part of loading).
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_support.h"

namespace {

namespace fs = std::filesystem;

constexpr const char* kScratchPrefix = "comuros-fuzz-scenario-";

// Scratch folders of fuzzers that are gone: libFuzzer does not always leave
// through exit() (a -max_total_time run did not), so the atexit cleanup below
// is not enough on its own.
void remove_stale_scratch() {
  std::error_code ignored;
  for (const fs::directory_entry& entry : fs::directory_iterator(fs::temp_directory_path(), ignored)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kScratchPrefix, 0) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + std::strlen(kScratchPrefix), &end, 10);
    if (pid <= 0 || *end != '\0' || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove_all(entry.path(), ignored);
  }
}

const fs::path& scratch() {
  static const fs::path dir = [] {
    comuros::fuzz::use_source_tree_home();
    remove_stale_scratch();
    const fs::path d = fs::temp_directory_path() / (kScratchPrefix + std::to_string(::getpid()));
    fs::create_directories(d);
    fs::copy_file(fs::path(COMUROS_SOURCE_DIR) / "scenarios/hardware_experiment/robot_config.json",
                  d / "robot_config.json", fs::copy_options::overwrite_existing);
    // Removed at exit (libFuzzer exits through exit() on success and on most findings).
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(scratch(), ignored);
    });
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::string variant;
  if (text.size() > 1 && text[0] == '#') {
    const std::size_t newline = text.find('\n');
    if (newline != std::string::npos) {
      variant = text.substr(0, newline);
      text.erase(0, newline + 1);
    }
  }
  {
    std::ofstream out(scratch() / "scenario.json", std::ios::binary | std::ios::trunc);
    out << text;
  }
  (void)comuros::scenario::load((scratch()).string() + variant);
  return 0;
}
