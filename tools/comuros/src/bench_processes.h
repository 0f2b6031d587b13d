// What the process-based benchmarks (latency, scale, gateway) share: a DDS
// domain/partition of their own for the children, and reading a child's log.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "comuros/dds/participant.h"
#include "comuros/process/process_group.h"

namespace comuros::cli {

// The caller's COMUROS_DOMAIN, and COMUROS_PARTITION or a fresh "bench-<name>-<pid>"
// partition, so a benchmark never talks to a system already running.
dds::ParticipantOptions bench_participant_options(const std::string& name);
// The environment children get: domain, partition, log level.
std::map<std::string, std::string> bench_child_env(const dds::ParticipantOptions& options);

// Waits until a line of `log` contains `marker` and returns the rest of that
// line after the marker (nullopt at the timeout).
std::optional<std::string> wait_for_log_line(const std::filesystem::path& log, const std::string& marker,
                                             std::chrono::milliseconds timeout);

// The child's log directory: --logs or /tmp/comuros-bench-NAME-<pid>.
std::filesystem::path bench_log_dir(const std::string& name, const std::string& logs_option);

// CPU seconds used so far by each of `children` (0 for one that is gone).
std::map<pid_t, double> cpu_seconds_now(const std::vector<process::Child>& children);

// The CPU `children` used since `before` (cpu_seconds_now) over `window_s`,
// in % of one core: all of it, and by kind_of(child name).
struct CpuUse {
  double percent = 0.0;
  double seconds = 0.0;
  std::map<std::string, double> percent_by_kind;
};
CpuUse cpu_since(const std::vector<process::Child>& children, const std::map<pid_t, double>& before, double window_s,
                 const std::function<std::string(const std::string&)>& kind_of);

}  // namespace comuros::cli
