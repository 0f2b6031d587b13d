// The processes of a soak run and their RSS over time. A process that was
// killed and started again is a new incarnation with its own samples and its
// own warm-up, so a restart neither hides nor fakes a leak.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace comuros::cli {

struct RssSample {
  double t_s;  // seconds since the run started
  std::uint64_t rss_kb;
};

struct Incarnation {
  std::string name;   // service name, e.g. task-manager, driver-sim/waffle
  int number = 0;     // 0 = started with the system, 1 = first restart, ...
  pid_t pid = -1;
  double started_s = 0.0;
  std::optional<double> ended_s;  // killed, or exited on its own
  std::vector<RssSample> samples;
};

// Figures of one incarnation after its warm-up (nullopt fields: no sample after warm-up).
struct IncarnationSummary {
  std::string name;
  int number = 0;
  pid_t pid = -1;
  double started_s = 0.0;
  std::optional<double> ended_s;
  size_t samples = 0;
  std::optional<std::uint64_t> warmup_rss_kb;  // first sample at or after started + warm-up
  std::optional<std::uint64_t> end_rss_kb;     // last sample
  std::optional<std::uint64_t> max_rss_kb;     // after warm-up
  std::optional<double> growth_pct;            // (end - warm-up) / warm-up
  double window_s = 0.0;                       // time between the warm-up sample and the last
};

class ProcessIncarnations {
 public:
  void started(const std::string& name, pid_t pid, double t_s);
  void ended(const std::string& name, double t_s);
  // Reads VmRSS of every live incarnation; returns (name, kB) of those read.
  std::vector<std::pair<std::string, std::uint64_t>> sample(double t_s);
  std::optional<pid_t> pid_of(const std::string& name) const;
  std::vector<std::string> names() const;  // in order of first start
  std::vector<IncarnationSummary> summarize(double warmup_s) const;
  std::vector<Incarnation> all() const;

 private:
  mutable std::mutex mutex_;
  std::vector<Incarnation> all_;
};

}  // namespace comuros::cli
