// What a soak run prints and writes: the RSS table (a row every
// table_every_s), the summary (rounds, faults, RSS per incarnation after
// warm-up, stuck tasks) and the same as JSON for --json.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "process_incarnations.h"
#include "soak_config.h"
#include "soak_disruptor.h"
#include "stall_tracker.h"

namespace comuros::cli {

struct RoundRecord {
  int number = 0;
  std::vector<std::string> commands;
  double started_s = 0.0;
  double ended_s = 0.0;
  // completed | timed-out | cut-off (the run's time ended while it was running, within its timeout)
  std::string outcome;
  std::string detail;
  int resends = 0;  // commands sent again because nothing answered them in time
};

struct SoakResult {
  std::string scenario;
  unsigned long long seed = 0;
  double duration_s = 0.0;
  std::vector<RoundRecord> rounds;
  std::vector<DisruptionRecord> disruptions;
  std::vector<IncarnationSummary> processes;
  std::vector<StuckTask> stuck;
  bool fail_on_growth = false;
  std::vector<std::string> failures;  // why the exit code is not 0
};

// Short column labels: world, gateway, classifier, task-mgr, d/ROBOT, a/ROBOT.
std::string process_label(const std::string& name);
void print_rss_header(std::FILE* out, const std::vector<std::string>& names);
void print_rss_row(std::FILE* out, double t_s, int rounds_done, const std::vector<std::string>& names,
                   const std::vector<std::pair<std::string, std::uint64_t>>& sample);
void print_summary(std::FILE* out, const SoakConfig& config, const SoakResult& result);
nlohmann::json to_json(const SoakConfig& config, const SoakResult& result, const ProcessIncarnations& incarnations);

// Fills result.failures: stuck tasks, failed rounds, faults not recovered
// (freeze is never recovered, by design: it is reported as such, not as a
// failure by itself), and with `fail_on_growth` incarnations over the target.
void judge(const SoakConfig& config, SoakResult& result);

}  // namespace comuros::cli
