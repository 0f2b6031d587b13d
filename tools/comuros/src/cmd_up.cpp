// comuros up: start a scenario's whole system and keep it running until
// Ctrl-C, for use with say / event / tasks / watch / wait from other shells.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "command.h"
#include "comuros/env.h"
#include "comuros/service/args.h"
#include "mission_observer.h"
#include "system_launcher.h"

namespace comuros::cli {

namespace {

using namespace std::chrono_literals;

std::atomic<bool> stop{false};
void on_signal(int) { stop = true; }

int up_command(int argc, char** argv) {
  auto args = service::Args::parse(argc, argv, {"scenario", "llm", "llm-config", "logs"}, 2);
  if (!args) {
    std::fprintf(stderr, "comuros up: %s\n", args.error().message.c_str());
    return 2;
  }
  auto scenario = scenario::load(args->get("scenario", "hardware_experiment"));
  if (!scenario) {
    std::fprintf(stderr, "comuros up: %s\n", scenario.error().message.c_str());
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // Unlike the demo, `up` uses the caller's partition as is, so other
  // commands started with the same environment find the system.
  const auto options = dds::ParticipantOptions::from_env("comuros-up");
  SystemOptions system;
  system.scenario_spec = args->get("scenario", "hardware_experiment");
  system.llm_spec = args->get("llm", "");
  // The children run in their own directories' context: the file must be found from anywhere.
  if (args->has("llm-config")) system.llm_config = std::filesystem::absolute(args->get("llm-config")).string();
  system.env = {{"COMUROS_DOMAIN", std::to_string(options.domain_id)},
                {"COMUROS_PARTITION", options.partition},
                {"COMUROS_TIME_SCALE",
                 std::to_string(env::number("COMUROS_TIME_SCALE", scenario->time_scale, 0.01, 1000.0))}};
  const std::string log_dir = args->get("logs", "/tmp/comuros-up-" + std::to_string(getpid()));
  dds::Participant participant(options);
  MissionObserver observer(participant, {});
  process::ProcessGroup group(log_dir);
  if (Status started = start_system(group, *scenario, system); !started) {
    std::fprintf(stderr, "comuros up: %s\n", started.error().message.c_str());
    return 1;
  }
  if (Status ready = wait_until_ready(group, observer, *scenario, 30s, [] { return !stop.load(); }); !ready) {
    std::fprintf(stderr, "comuros up: %s\n", ready.error().message.c_str());
    return 1;
  }
  std::printf("comuros up: %s ready on COMUROS_DOMAIN=%d COMUROS_PARTITION='%s' (%zu processes, logs in %s); Ctrl-C "
              "stops it\n", scenario->name.c_str(), options.domain_id, options.partition.c_str(),
              group.children().size(), log_dir.c_str());
  std::fflush(stdout);
  int status = 0;
  while (!stop) {
    for (const auto& [name, exit_status] : group.reap()) {
      std::fprintf(stderr, "comuros up: %s exited (status %d); stopping everything\n", name.c_str(), exit_status);
      status = 1;
      stop = true;
    }
    std::this_thread::sleep_for(100ms);
  }
  group.stop();
  return status;
}

}  // namespace

const bool up_registered = register_command(
    "up", {"up [--scenario NAME|DIR|FILE] [--llm SPEC] [--llm-config FILE] [--logs DIR]",
           "start the scenario's whole system and keep it running until Ctrl-C (use say/event/tasks/watch/wait)",
           up_command});

}  // namespace comuros::cli
