// Starts every process of a scenario's system as local children: world sim,
// gateway, classifier, task manager, and per robot a sim driver and an agent.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "comuros/dds/participant.h"
#include "comuros/expected.h"
#include "comuros/process/process_group.h"
#include "comuros/scenario/scenario.h"

namespace comuros::cli {

struct SystemOptions {
  std::string scenario_spec;
  std::string llm_spec;                       // "" = routes from deploy/llm.json
  std::map<std::string, std::string> env;     // COMUROS_DOMAIN, COMUROS_PARTITION, ...
  std::string llm_config;                     // "" = deploy/llm.json; else the gateway's --config FILE
  std::vector<std::string> task_manager_args;  // appended to the task manager's command line
};

// The DDS setting of a command that starts its own system (`comuros demo`,
// `comuros soak`): its participant from the environment, on a fresh partition
// PREFIX-... unless COMUROS_PARTITION chose one; the time scale (the
// scenario's unless COMUROS_TIME_SCALE says otherwise); the children's
// environment to match.
struct OwnSystem {
  dds::ParticipantOptions participant;
  double time_scale = 1.0;
  std::map<std::string, std::string> env;  // COMUROS_DOMAIN, COMUROS_PARTITION, COMUROS_TIME_SCALE
};
OwnSystem own_system(const std::string& participant_name, const std::string& partition_prefix,
                     const scenario::Scenario& scenario);

// Service names each child announces on comuros/services, for readiness.
std::vector<std::string> expected_services(const scenario::Scenario& scenario);

// The child of every process of the system; the world's snapshot and the task
// manager's journal live in `state_dir` (so a restarted child continues the run).
std::vector<process::ChildSpec> system_specs(const std::filesystem::path& state_dir, const scenario::Scenario& scenario,
                                             const SystemOptions& options);
// Starts every child of system_specs(group.log_dir(), ...).
Status start_system(process::ProcessGroup& group, const scenario::Scenario& scenario, const SystemOptions& options);

class MissionObserver;
// Waits until every expected service announced "ready" and every robot's
// state arrived. Fails early (with the tail of its log) if a child exits, or
// when `keep_waiting` turns false (Ctrl-C).
Status wait_until_ready(process::ProcessGroup& group, const MissionObserver& observer, const scenario::Scenario& scenario,
                        std::chrono::milliseconds timeout, const std::function<bool()>& keep_waiting);

// The last lines of a child's log, for error messages.
std::string log_tail(const std::filesystem::path& log, size_t lines);

// An error naming the first child of `group` that exited since the last look
// (its exit status and the end of its log), or success if none did.
Status no_child_exited(process::ProcessGroup& group);

}  // namespace comuros::cli
