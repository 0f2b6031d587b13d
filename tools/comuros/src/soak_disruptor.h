// The random faults of a soak run, on their own thread: at seeded random
// moments it kills a process (SIGKILL) and starts it again as the crash
// harness does (reaped, a pause, the same command line, ready again with its
// new pid), freezes one (SIGSTOP), or publishes a raw event. Also notices and
// restarts a child that exited on its own. Every fault is recorded with the
// round it fell in, so a run can be read and replayed (same seed).
#pragma once

#include <sys/types.h>

#include <atomic>
#include <functional>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "comuros/dds/writer.h"
#include "comuros/process/process_group.h"
#include "mission_observer.h"
#include "process_incarnations.h"
#include "soak_config.h"

namespace comuros::cli {

struct DisruptionRecord {
  double t_s = 0.0;  // run time of the fault
  int round = 0;
  std::string kind;  // kill | freeze | event | exited (a child that ended on its own)
  std::string process;
  pid_t pid = -1;
  pid_t new_pid = -1;       // kill/exited: the restarted incarnation
  double restart_after_s = 0.0;
  bool recovered = true;    // kill/exited: ready again; freeze: false (never resumed); event: written
  double ready_after_s = 0.0;  // from the fault until the new incarnation said ready
  std::string detail;
  bool cut_off = false;  // the run ended before the restart or before it was ready: not judged
};

class SoakDisruptor {
 public:
  // `specs`: the system's children by service name (the restart command lines).
  SoakDisruptor(const SoakConfig& config, unsigned long long seed, process::ProcessGroup& group,
                std::map<std::string, process::ChildSpec> specs, ProcessIncarnations& incarnations,
                const MissionObserver& observer, dds::Writer<RawEvent>& raw_events, std::function<double()> now_s,
                const std::atomic<int>& round);
  ~SoakDisruptor();  // stop()

  void start();
  // Stops the thread (a restart in progress finishes first) and resumes frozen processes.
  void stop();
  std::vector<DisruptionRecord> records() const;

 private:
  void run();
  void inject(const SoakFault& fault);
  void kill_and_restart(const std::string& name, const SoakFault& fault);
  // Waits up to `timeout_s` for a chat message containing `text` written after `since_wall_s`.
  bool wait_for_chat(const std::string& text, double since_wall_s, double timeout_s);
  void restart_exited(const std::string& name, int status);
  // Starts `name` again (log "name#N") and waits until it is ready with its new pid.
  bool restart(const std::string& name, DisruptionRecord& record, double fault_at_s);
  bool sleep_s(double seconds);  // false when stopping
  std::string resolve(const std::string& pattern);
  void note(DisruptionRecord record);

  const SoakConfig& config_;
  process::ProcessGroup& group_;
  std::map<std::string, process::ChildSpec> specs_;
  ProcessIncarnations& incarnations_;
  const MissionObserver& observer_;
  dds::Writer<RawEvent>& raw_events_;
  std::function<double()> now_s_;
  const std::atomic<int>& round_;
  std::mt19937_64 rng_;
  std::map<std::string, int> restarts_;
  std::map<std::string, std::string> log_names_;  // service -> current child (log) name
  std::vector<pid_t> frozen_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
  mutable std::mutex mutex_;
  std::vector<DisruptionRecord> records_;
};

}  // namespace comuros::cli
