#include "bench_processes.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "comuros/bench/process_usage.h"

namespace comuros::cli {

dds::ParticipantOptions bench_participant_options(const std::string& name) {
  dds::ParticipantOptions options = dds::ParticipantOptions::from_env("comuros-bench-" + name);
  if (std::getenv("COMUROS_PARTITION") == nullptr) options.partition = "bench-" + name + "-" + std::to_string(getpid());
  return options;
}

std::map<std::string, std::string> bench_child_env(const dds::ParticipantOptions& options) {
  std::map<std::string, std::string> env{{"COMUROS_DOMAIN", std::to_string(options.domain_id)},
                                         {"COMUROS_PARTITION", options.partition}};
  if (const char* level = std::getenv("COMUROS_LOG_LEVEL")) env["COMUROS_LOG_LEVEL"] = level;
  return env;
}

std::optional<std::string> wait_for_log_line(const std::filesystem::path& log, const std::string& marker,
                                             std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);) {
      const auto at = line.find(marker);
      if (at != std::string::npos) return line.substr(at + marker.size());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return std::nullopt;
}

std::filesystem::path bench_log_dir(const std::string& name, const std::string& logs_option) {
  if (!logs_option.empty()) return logs_option;
  return std::filesystem::temp_directory_path() / ("comuros-bench-" + name + "-" + std::to_string(getpid()));
}

std::map<pid_t, double> cpu_seconds_now(const std::vector<process::Child>& children) {
  std::map<pid_t, double> used;
  for (const process::Child& child : children) used[child.pid] = bench::cpu_seconds(child.pid).value_or(0.0);
  return used;
}

CpuUse cpu_since(const std::vector<process::Child>& children, const std::map<pid_t, double>& before, double window_s,
                 const std::function<std::string(const std::string&)>& kind_of) {
  CpuUse use;
  const double window = std::max(window_s, 1e-3);
  for (const process::Child& child : children) {
    const auto at_start = before.find(child.pid);
    const double start = at_start != before.end() ? at_start->second : 0.0;
    const double seconds = bench::cpu_seconds(child.pid).value_or(start) - start;
    use.seconds += seconds;
    use.percent += 100.0 * seconds / window;
    use.percent_by_kind[kind_of(child.name)] += 100.0 * seconds / window;
  }
  return use;
}

}  // namespace comuros::cli
