// `comuros bench NAME ...`: every benchmark registers itself here (one file
// per benchmark, cmd_bench_<name>.cpp), like the commands in command.h.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "comuros/expected.h"
#include "comuros/service/args.h"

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

// --NAME as a whole number in [min, max], `fallback` when absent; the error
// names the option, the range and what was given.
Expected<int> integer_option(const service::Args& args, const std::string& name, int fallback, int min, int max);

// "comuros bench NAME: MESSAGE" and the usage line on stderr; returns 2.
int bench_usage_error(const std::string& name, const std::string& usage, const std::string& message);
// "comuros bench NAME: MESSAGE" (and where the logs are, if any) on stderr; returns 1.
int bench_failure(const std::string& name, const std::string& message, const std::string& log_dir = "");

inline double ms_between(std::chrono::steady_clock::time_point from, std::chrono::steady_clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

}  // namespace comuros::cli
