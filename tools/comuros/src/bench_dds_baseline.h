// The raw DDS baseline of `comuros bench scale`: as many bare participants
// (comuros-bench-peer, one per process) as the system has processes, with the
// same discovery settings and the QoS and content filter of the assignment and
// status topics, so each figure of the system stands next to what DDS alone
// costs on the same machine:
//  - discovery: first spawn -> every peer answered a probe;
//  - idle CPU of all peers (and of the processes both share: the discovery server);
//  - dispatch: one assignment to each of the robots' peers -> every status back.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "comuros/bench/stats.h"
#include "comuros/dds/participant.h"
#include "comuros/expected.h"
#include "comuros/process/process_group.h"

namespace comuros::cli {

struct DdsBaselineOptions {
  std::vector<std::string> addressed;  // peers that get an assignment each round (the robots' names)
  int other_peers = 0;                 // more peers that only exist, so the process count is the system's
  int rounds = 10;                     // dispatch rounds
  std::chrono::milliseconds idle_window{10000};
  std::chrono::milliseconds timeout{180000};
  std::map<std::string, std::string> child_env;  // domain, partition, discovery settings
  std::vector<process::Child> shared;            // processes the system uses too (the discovery server)
};

struct DdsBaseline {
  int processes = 0;
  double spawn_ms = 0.0;
  double all_answered_ms = 0.0;  // first spawn -> every peer answered
  double idle_window_s = 0.0;
  double idle_cpu_percent = 0.0;  // % of one core, peers + shared
  bench::Summary rss_mb;          // per peer
  bench::Summary dispatch_ms;     // per round: assignments written -> every status back
  double dispatch_cpu_ms = 0.0;   // CPU of peers + shared per round (mean over the rounds)
};

// Runs the baseline with its peers in `log_dir` and stops them before it
// returns. `participant` is this process's (it writes the assignments).
Expected<DdsBaseline> measure_dds_baseline(dds::Participant& participant, const std::filesystem::path& log_dir,
                                           const DdsBaselineOptions& options);

}  // namespace comuros::cli
