// `comuros fuzz NAME [--seconds S]` / `comuros fuzz --list`: runs one libFuzzer
// target longer than the test suite does (30 s). It runs tools/run-fuzz.sh of
// the source tree (COMUROS_HOME), which builds the target with clang in
// build-fuzz/ unless it is there already, replays the target's regression
// inputs, then fuzzes for S seconds. Unknown names are refused by the script
// with the list of targets.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "command.h"
#include "comuros/paths.h"

namespace comuros::cli {
namespace {

constexpr const char* kUsage = "fuzz NAME [--seconds S] | fuzz --list";

int fuzz_command(int argc, char** argv) {
  const std::string script = (home_dir() / "tools" / "run-fuzz.sh").string();
  if (access(script.c_str(), R_OK) != 0) {
    std::fprintf(stderr, "comuros fuzz: %s not found (set COMUROS_HOME to the source tree)\n", script.c_str());
    return 1;
  }
  std::vector<std::string> args{"bash", script};
  std::string name;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--list") {
      args.push_back("--list");
    } else if (arg == "--seconds") {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "comuros fuzz: --seconds needs a value (usage: comuros %s)\n", kUsage);
        return 2;
      }
      args.push_back("--seconds");
      args.push_back(argv[++i]);
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "comuros fuzz: unknown option %s (usage: comuros %s)\n", arg.c_str(), kUsage);
      return 2;
    } else if (name.empty()) {
      name = arg;
    } else {
      std::fprintf(stderr, "comuros fuzz: one target at a time (usage: comuros %s)\n", kUsage);
      return 2;
    }
  }
  const bool list = args.size() > 2 && args[2] == "--list";
  if (name.empty() && !list) {
    std::fprintf(stderr, "comuros fuzz: name a target (usage: comuros %s; `comuros fuzz --list` lists them)\n", kUsage);
    return 2;
  }
  if (!name.empty()) args.push_back(name);
  std::vector<char*> raw;
  for (std::string& a : args) raw.push_back(a.data());
  raw.push_back(nullptr);
  execvp("bash", raw.data());
  std::fprintf(stderr, "comuros fuzz: cannot run bash: %s\n", std::strerror(errno));
  return 1;
}

const bool registered = register_command(
    "fuzz", {kUsage,
             "run a libFuzzer target (plan_validator, text_plan, scenario, program_check) for S seconds "
             "(default 30) after replaying its regression inputs; builds it with clang in build-fuzz/ if needed",
             fuzz_command});

}  // namespace
}  // namespace comuros::cli
