// The machine a benchmark ran on, printed with every result: figures from a
// loaded 2-core box and a quiet workstation are not comparable.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace comuros::bench {

struct LoadAverage {
  double one = 0, five = 0, fifteen = 0;
};

struct MachineInfo {
  int cores = 0;            // online CPUs
  std::string cpu_model;    // /proc/cpuinfo "model name"
  std::string kernel;       // uname -r
  std::string build_type;   // CMAKE_BUILD_TYPE of this build
  LoadAverage load;         // when the benchmark started
  std::string started_utc;  // ISO 8601
};

LoadAverage load_average();  // /proc/loadavg (zeros if unreadable)
MachineInfo machine_info();

nlohmann::json to_json(const LoadAverage& load);
nlohmann::json to_json(const MachineInfo& machine);
// One line: "2 cores, Intel(R) Xeon(R) ..., Linux 6.1, Release build, load 0.52 0.80 1.10, 2026-12-12T14:00:00Z"
std::string describe(const MachineInfo& machine);

}  // namespace comuros::bench
