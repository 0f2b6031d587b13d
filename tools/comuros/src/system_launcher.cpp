#include "system_launcher.h"

#include <deque>
#include <fstream>
#include <thread>

#include "comuros/env.h"
#include "comuros/ids.h"
#include "mission_observer.h"

namespace comuros::cli {

OwnSystem own_system(const std::string& participant_name, const std::string& partition_prefix,
                     const scenario::Scenario& scenario) {
  OwnSystem own;
  own.participant = dds::ParticipantOptions::from_env(participant_name);
  if (own.participant.partition.empty()) own.participant.partition = unique_id(partition_prefix);
  own.time_scale = env::number("COMUROS_TIME_SCALE", scenario.time_scale, 0.01, 1000.0);
  own.env = {{"COMUROS_DOMAIN", std::to_string(own.participant.domain_id)},
             {"COMUROS_PARTITION", own.participant.partition},
             {"COMUROS_TIME_SCALE", std::to_string(own.time_scale)}};
  return own;
}

std::vector<std::string> expected_services(const scenario::Scenario& scenario) {
  std::vector<std::string> names{"world-sim", "llm-gateway", "event-classifier", "task-manager"};
  for (const scenario::RobotSpec& robot : scenario.robots) {
    names.push_back("driver-sim/" + robot.name);
    names.push_back("robot-agent/" + robot.name);
  }
  return names;
}

std::vector<process::ChildSpec> system_specs(const std::filesystem::path& state_dir, const scenario::Scenario& scenario,
                                             const SystemOptions& options) {
  const auto bin = process::executable_dir();
  // Every service loads the same variant (its disruptions, robots, rules), not only the demo script.
  const std::string scenario_file =
      (scenario.directory / "scenario.json").string() + (scenario.variant.empty() ? "" : "#" + scenario.variant);
  std::vector<process::ChildSpec> specs;
  // The world's snapshot, like the journal, lives with this run's logs: a restarted world continues this run.
  specs.push_back({"world-sim", bin / "comuros-world-sim",
                   {"--scenario", scenario_file, "--snapshot", (state_dir / "world.snapshot").string()},
                   options.env});
  std::vector<std::string> gateway_args;
  if (!options.llm_config.empty()) gateway_args = {"--config", options.llm_config};
  if (!options.llm_spec.empty()) gateway_args.insert(gateway_args.end(), {"--llm", options.llm_spec});
  specs.push_back({"llm-gateway", bin / "comuros-llm-gateway", gateway_args, options.env});
  specs.push_back({"event-classifier", bin / "comuros-event-classifier", {"--scenario", scenario_file}, options.env});
  // The journal lives with this run's logs: a fresh system starts a fresh mission.
  std::vector<std::string> task_manager_args{"--scenario", scenario_file, "--journal",
                                             (state_dir / "task-manager.journal").string()};
  task_manager_args.insert(task_manager_args.end(), options.task_manager_args.begin(), options.task_manager_args.end());
  specs.push_back({"task-manager", bin / "comuros-task-manager", task_manager_args, options.env});
  for (const scenario::RobotSpec& robot : scenario.robots) {
    specs.push_back({"driver-sim/" + robot.name, bin / "comuros-driver-sim",
                     {"--scenario", scenario_file, "--robot", robot.name}, options.env});
    specs.push_back({"robot-agent/" + robot.name, bin / "comuros-robot-agent",
                     {"--scenario", scenario_file, "--robot", robot.name}, options.env});
  }
  return specs;
}

Status start_system(process::ProcessGroup& group, const scenario::Scenario& scenario, const SystemOptions& options) {
  for (const process::ChildSpec& spec : system_specs(group.log_dir(), scenario, options)) {
    auto started = group.start(spec);
    if (!started) return started.error();
  }
  return {};
}

std::string log_tail(const std::filesystem::path& log, size_t lines) {
  std::ifstream in(log);
  std::deque<std::string> tail;
  for (std::string line; std::getline(in, line);) {
    tail.push_back(line);
    if (tail.size() > lines) tail.pop_front();
  }
  std::string out;
  for (const std::string& line : tail) out += "    " + line + "\n";
  return out;
}

Status no_child_exited(process::ProcessGroup& group) {
  for (const auto& [name, status] : group.reap()) {
    for (const process::Child& child : group.children()) {
      if (child.name == name) {
        return make_error(ErrorCode::kFailed, name + " exited early (status " + std::to_string(status) + "); " +
                                                  child.log.string() + " ends with:\n" + log_tail(child.log, 8));
      }
    }
  }
  return {};
}

Status wait_until_ready(process::ProcessGroup& group, const MissionObserver& observer, const scenario::Scenario& scenario,
                        std::chrono::milliseconds timeout, const std::function<bool()>& keep_waiting) {
  const auto expected = expected_services(scenario);
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (Status alive = no_child_exited(group); !alive) return alive;
    const auto ready = observer.ready_services();
    std::string missing;
    for (const std::string& name : expected) {
      if (ready.count(name) == 0) missing += " " + name;
    }
    if (missing.empty() && observer.robots_with_state().size() == scenario.robots.size()) return {};
    if (!keep_waiting()) return make_error(ErrorCode::kCancelled, "interrupted while starting");
    if (std::chrono::steady_clock::now() >= until) {
      return make_error(ErrorCode::kTimeout, "not ready within " + std::to_string(timeout.count() / 1000) + " s:" +
                                                 (missing.empty() ? std::string(" robot states") : missing));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace comuros::cli
