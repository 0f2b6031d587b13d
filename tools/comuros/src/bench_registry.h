// `comuros bench NAME ...`: every benchmark registers itself here (one file
// per benchmark, cmd_bench_<name>.cpp), like the commands in command.h.
#pragma once

#include <functional>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace comuros::cli {

struct Benchmark {
  std::string usage;    // options after "bench NAME"
  std::string summary;  // what it measures
  // argv[1] is "bench", argv[2] the benchmark's name; options start at argv[3].
  std::function<int(int argc, char** argv)> run;
};

std::map<std::string, Benchmark>& benchmarks();
bool register_benchmark(const std::string& name, Benchmark benchmark);

// Prints a benchmark's result: the readable table on stdout, and the JSON to
// FILE (`--json FILE`) or, with `--json -`, on stdout (the table then goes to
// stderr). Returns the exit code (1 if the file cannot be written).
int emit_result(const std::string& name, const nlohmann::json& result, const std::string& table,
                const std::string& json_target);

}  // namespace comuros::cli
