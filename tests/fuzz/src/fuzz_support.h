// Shared setup of the fuzz targets: the canonical scenario (loaded once, from
// the source tree) that plans are read and checked against.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include "comuros/scenario/scenario.h"

namespace comuros::fuzz {

// Scenario data (robots/types, scenarios/) comes from the source tree.
inline void use_source_tree_home() { setenv("COMUROS_HOME", COMUROS_SOURCE_DIR, 0); }

inline const scenario::Scenario& hardware_experiment() {
  static const scenario::Scenario loaded = [] {
    use_source_tree_home();
    auto s = scenario::load("hardware_experiment");
    if (!s) {
      std::fprintf(stderr, "fuzz setup: %s\n", s.error().message.c_str());
      std::abort();
    }
    return *s;
  }();
  return loaded;
}

// Input layout of the plan targets: "COMMAND\nMODEL OUTPUT" (no newline: all model output).
struct CommandAndReply {
  std::string command;
  std::string reply;
};
inline CommandAndReply split_command(const std::string& input) {
  const std::size_t newline = input.find('\n');
  if (newline == std::string::npos) return {"", input};
  return {input.substr(0, newline), input.substr(newline + 1)};
}

}  // namespace comuros::fuzz
