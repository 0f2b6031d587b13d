// Fuzzes the scenario loader: the input is a scenario.json, written into a
// scratch folder next to a copy of the canonical robot config, and loaded as
// the services load it. An input starting with "#NAME\n" is loaded as
// variant NAME (the variant merge is part of loading).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_support.h"

namespace {

namespace fs = std::filesystem;

const fs::path& scratch() {
  static const fs::path dir = [] {
    comuros::fuzz::use_source_tree_home();
    const fs::path d = fs::temp_directory_path() / ("comuros-fuzz-scenario-" + std::to_string(::getpid()));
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
