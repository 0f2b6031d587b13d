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

}  // namespace comuros::cli
