// What `comuros soak` does, from a file (the scenario's soak.json by default):
// the rounds of commands it loops, the faults it injects and how often, the
// sampling, warm-up and time limits. Command-line options override the file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "comuros/expected.h"

namespace comuros::cli {

// One fault the soak may inject.
struct SoakFault {
  // kill:   SIGKILL the process, start it again after `restart_after_s` (the crash harness's mechanics)
  // freeze: SIGSTOP the process and leave it stopped (a process that never answers; not recovered)
  // event:  publish a raw event (`source`, `text`) as a sensor or person would
  std::string kind;
  std::string process;  // kill/freeze: a service name; "driver-sim/*" or "robot-agent/*" picks one robot at random
  double restart_after_s = 0.5;
  // kill: first wait (at most restart_after_chat_timeout_s) for a chat message containing this text,
  // "{robot}" = the robot of driver-sim/ROBOT or robot-agent/ROBOT; as the crash harness restarts an agent
  // once the task manager reported it lost (nothing is said for a robot without unfinished work).
  std::string restart_after_chat;
  double restart_after_chat_timeout_s = 8.0;
  std::string source;
  std::string text;
};

struct SoakConfig {
  std::filesystem::path file;  // where it was read from
  double duration_s = 1800.0;
  unsigned long long seed = 0;  // 0 = a fresh random seed (printed)
  double warmup_s = 120.0;
  double sample_every_s = 5.0;
  double table_every_s = 60.0;   // a row of the RSS table this often
  double disrupt_every_s = 60.0; // mean gap between faults (each gap drawn from [0.5, 1.5] x this)
  double first_disruption_s = 0.0;  // 0 = one gap after the first round starts
  double round_timeout_s = 120.0;
  double round_pause_s = 1.0;    // between a finished round and the next
  // A command the task manager neither answered nor planned within this time is sent again with
  // the same id (it may have been written while the task manager was down; repeats are ignored by id).
  double command_resend_s = 5.0;
  double watchdog_s = 30.0;      // the task manager's --watchdog for this run
  double growth_target_pct = 5.0;
  double growth_min_window_s = 300.0;  // --fail-on-growth judges incarnations observed this long after warm-up
  std::vector<std::vector<std::string>> rounds;  // command lists, used in turn
  std::vector<SoakFault> faults;
};

// Reads and checks a soak file; errors name the file, the field and the fix.
Expected<SoakConfig> load_soak_config(const std::filesystem::path& file);

}  // namespace comuros::cli
