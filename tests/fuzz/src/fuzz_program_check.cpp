// Fuzzes the robot program validator: the static checks every Lua program
// passes before the sandbox runs it (text only, size, syntax, global names
// read from the compiled chunk).
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>

#include "comuros/agent/program_check.h"

namespace {

// A quadruped's primitives and the sandbox's helpers (robots/types/quadruped.json, sandbox.cpp).
const std::set<std::string>& builtins() {
  static const std::set<std::string> names = {
      "go_to", "find", "pick", "place", "sit", "stand", "stop", "wait", "log", "print", "pairs", "ipairs",
      "math", "string", "table", "tostring", "tonumber", "type", "setmetatable", "error", "pcall", "select"};
  return names;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string source(reinterpret_cast<const char*>(data), size);
  (void)comuros::agent::check_program(source, builtins());
  (void)comuros::agent::global_uses(source);
  return 0;
}
