// Stuck tasks of a soak run, from the outside over DDS: every step the task
// manager's watchdog marks in the plan (PlanStep.detail "stalled: ..."), with
// the round it belonged to, its robots and how long it showed no progress,
// plus every round that did not end within its timeout.
#pragma once

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "comuros/dds/topics.h"

namespace comuros::cli {

struct StuckTask {
  std::string source;   // watchdog | round-timeout
  int round = 0;
  std::string step;     // step id ("" for a round as a whole)
  std::string robots;   // comma-separated
  std::string task;
  double since_s = 0.0;   // run time when it was first seen stuck
  double stuck_s = 0.0;   // how long without progress (watchdog deadline + time flagged), or the round's run time
  bool cleared = false;   // the step moved again / the round ended later
};

class StallTracker {
 public:
  explicit StallTracker(double watchdog_s) : watchdog_s_(watchdog_s) {}
  // Looks at a plan snapshot at run time `t_s`, during round `round`.
  void observe(const Plan& plan, int round, double t_s);
  void round_timed_out(int round, const std::string& what, double since_s, double t_s);
  std::vector<StuckTask> stuck() const;

 private:
  double watchdog_s_;
  mutable std::mutex mutex_;
  std::map<std::string, size_t> open_;  // step id -> index in found_
  std::vector<StuckTask> found_;
};

}  // namespace comuros::cli
