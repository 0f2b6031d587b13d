// `comuros bench NAME`: dispatches to the benchmark registered as NAME
// (bench_registry.h): planning (scores), latency, scale, prompt, gateway.
#include <cstdio>
#include <cstring>

#include "bench_registry.h"
#include "command.h"

namespace comuros::cli {
namespace {

void list_benchmarks(std::FILE* out) {
  std::fprintf(out, "usage: comuros bench NAME [options]\nbenchmarks:\n");
  for (const auto& [name, benchmark] : benchmarks()) {
    std::fprintf(out, "  bench %s %s\n      %s\n", name.c_str(), benchmark.usage.c_str(), benchmark.summary.c_str());
  }
}

int bench_command(int argc, char** argv) {
  if (argc < 3 || std::strcmp(argv[2], "--help") == 0) {
    list_benchmarks(argc < 3 ? stderr : stdout);
    return argc < 3 ? 2 : 0;
  }
  const auto found = benchmarks().find(argv[2]);
  if (found == benchmarks().end()) {
    std::fprintf(stderr, "comuros bench: unknown benchmark '%s'\n", argv[2]);
    list_benchmarks(stderr);
    return 2;
  }
  return found->second.run(argc, argv);
}

const bool registered = register_command(
    "bench", {"bench NAME [options] (planning, latency, scale, prompt, gateway; 'comuros bench --help' lists them)",
              "benchmarks: planning scores, pipeline latency against raw DDS, scale, prompt size, gateway overhead",
              bench_command});

}  // namespace
}  // namespace comuros::cli
