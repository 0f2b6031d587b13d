#include "bench_registry.h"

#include <cstdio>
#include <fstream>

namespace comuros::cli {

std::map<std::string, Benchmark>& benchmarks() {
  static std::map<std::string, Benchmark> registry;
  return registry;
}

bool register_benchmark(const std::string& name, Benchmark benchmark) {
  benchmarks()[name] = std::move(benchmark);
  return true;
}

int bench_usage_error(const std::string& name, const std::string& usage, const std::string& message) {
  std::fprintf(stderr, "comuros bench %s: %s\nusage: comuros bench %s %s\n", name.c_str(), message.c_str(), name.c_str(),
               usage.c_str());
  return 2;
}

int bench_failure(const std::string& name, const std::string& message, const std::string& log_dir) {
  if (log_dir.empty()) std::fprintf(stderr, "comuros bench %s: %s\n", name.c_str(), message.c_str());
  else std::fprintf(stderr, "comuros bench %s: %s (logs in %s)\n", name.c_str(), message.c_str(), log_dir.c_str());
  return 1;
}

int emit_result(const std::string& name, const nlohmann::json& result, const std::string& table,
                const std::string& json_target) {
  if (json_target == "-") {
    std::fprintf(stderr, "%s", table.c_str());
    std::printf("%s\n", result.dump(1).c_str());
    return 0;
  }
  std::printf("%s", table.c_str());
  if (json_target.empty()) return 0;
  std::ofstream file(json_target);
  file << result.dump(1) << "\n";
  if (!file) {
    std::fprintf(stderr, "comuros bench %s: --json %s: could not write the file (does the folder exist?)\n",
                 name.c_str(), json_target.c_str());
    return 1;
  }
  std::printf("wrote %s\n", json_target.c_str());
  return 0;
}

Expected<int> integer_option(const service::Args& args, const std::string& name, int fallback, int min, int max) {
  if (!args.has(name)) return fallback;
  try {
    size_t used = 0;
    const int value = std::stoi(args.get(name), &used);
    if (used == args.get(name).size() && value >= min && value <= max) return value;
  } catch (const std::exception&) {
  }
  return make_error(ErrorCode::kInvalidArgument, "--" + name + ": a whole number from " + std::to_string(min) + " to " +
                                                     std::to_string(max) + ", got '" + args.get(name) + "'");
}

}  // namespace comuros::cli
