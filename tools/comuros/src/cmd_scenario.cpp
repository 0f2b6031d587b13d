// `comuros scenario check FILE...`: validates native scenario files and the
// original implementation's robot_config_*.json files; prints one JSON line
// per file, {file, format, robots, problems, warnings}, and exits 1 if any
// file has a problem (each names the file and the field), 2 for bad usage.
#include "command.h"

#include <cstdio>
#include <string>

#include "comuros/evaluation/scenario_check.h"
#include "comuros/service/args.h"

namespace comuros::cli {
namespace {

constexpr const char* kUsage = "scenario check FILE|DIR... [--schema-dir DIR]";

int scenario_command(int argc, char** argv) {
  if (argc < 3 || std::string(argv[2]) != "check") {
    std::fprintf(stderr, "comuros scenario: unknown or missing subcommand (usage: comuros %s)\n", kUsage);
    return 2;
  }
  auto args = service::Args::parse(argc, argv, {"schema-dir"}, 3);
  if (!args) {
    std::fprintf(stderr, "comuros scenario check: %s (usage: comuros %s)\n", args.error().message.c_str(), kUsage);
    return 2;
  }
  if (args->positional().empty()) {
    std::fprintf(stderr, "comuros scenario check: give at least one file (usage: comuros %s)\n", kUsage);
    return 2;
  }
  bool all_ok = true;
  for (const std::string& file : args->positional()) {
    const evaluation::ScenarioCheck check = args->has("schema-dir")
                                                ? evaluation::check_scenario_file(file, args->get("schema-dir"))
                                                : evaluation::check_scenario_file(file);
    std::printf("%s\n", check.to_json().dump().c_str());
    for (const std::string& problem : check.problems) std::fprintf(stderr, "error: %s\n", problem.c_str());
    all_ok = all_ok && check.ok();
  }
  return all_ok ? 0 : 1;
}

const bool registered = register_command(
    "scenario", {kUsage, "check scenario files (native scenario.json or original robot_config_*.json)", scenario_command});

}  // namespace
}  // namespace comuros::cli
