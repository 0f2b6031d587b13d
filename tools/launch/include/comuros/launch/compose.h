// A Docker Compose file read as the description of local processes: what
// `comuros launch` needs from each service (command, environment, depends_on,
// restart, stop settings). Docker-only fields (image, build, volumes, ports,
// networks, secrets, ...) are accepted and ignored; anything else is an error,
// so a typo cannot silently change what runs.
#pragma once

#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "comuros/expected.h"
#include "comuros/launch/variables.h"

namespace comuros::launch {

enum class RestartMode { kNo, kOnFailure, kAlways, kUnlessStopped };

struct RestartPolicy {
  RestartMode mode = RestartMode::kNo;
  std::optional<int> max_retries;  // on-failure:N; unset = the launcher's limit
};

enum class DependCondition { kStarted, kHealthy, kCompletedSuccessfully };

struct Dependency {
  std::string service;
  DependCondition condition = DependCondition::kStarted;
};

struct ServiceSpec {
  std::string name;
  int line = 0;                                        // where the service is defined (1-based)
  std::vector<std::string> command;                    // entrypoint + command, interpolated
  std::map<std::string, std::string> environment;      // set in the child on top of the launcher's environment
  std::vector<Dependency> depends_on;
  RestartPolicy restart;
  std::chrono::milliseconds stop_grace_period{10000};  // docker's default
  int stop_signal = 15;                                // SIGTERM
  std::string working_dir;                             // "" = the launcher's
  std::vector<std::string> profiles;                   // started only when a profile is active
};

struct ComposeProject {
  std::filesystem::path file;
  std::vector<ServiceSpec> services;  // in file order
  std::vector<std::string> warnings;  // e.g. unset variables

  const ServiceSpec* find(const std::string& name) const;
  std::vector<std::string> names() const;
};

// Reads and checks `file`. Errors name the file, line, service and field, say
// what is wrong and how to fix it.
Expected<ComposeProject> load_compose(const std::filesystem::path& file, const Variables& variables);
// The same from text (`where` names it in messages; relative env_file paths
// resolve against `directory`).
Expected<ComposeProject> parse_compose(const std::string& text, const std::string& where,
                                       const std::filesystem::path& directory, const Variables& variables);

const char* to_string(RestartMode mode);
const char* to_string(DependCondition condition);

}  // namespace comuros::launch
