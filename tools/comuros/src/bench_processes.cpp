#include "bench_processes.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <thread>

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

}  // namespace comuros::cli
