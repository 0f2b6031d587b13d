// Runs a compose project's services as local processes: starts each when its
// depends_on conditions hold, prefixes their output, restarts them by their
// policy, and stops everything (stop_signal, then SIGKILL after the service's
// stop_grace_period) when asked or when nothing is left to run.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "comuros/expected.h"
#include "comuros/launch/compose.h"
#include "comuros/launch/restart.h"
#include "comuros/launch/variables.h"

namespace comuros::launch {

struct LaunchOptions {
  // Exactly these services (their dependencies outside the list are assumed to
  // run elsewhere, e.g. on another machine); empty = every service whose
  // `profiles` are empty or active (COMPOSE_PROFILES).
  std::vector<std::string> only;
  std::filesystem::path bin_dir;  // where the project's executables are
  bool color = false;
  RestartLimits limits;
  // How long a service waits for a service_healthy / completed dependency.
  std::chrono::milliseconds dependency_timeout{120000};
};

class Supervisor {
 public:
  Supervisor(ComposeProject project, Variables variables, LaunchOptions options, std::FILE* out, std::FILE* messages);
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // Picks the services and checks each one's command and environment before
  // anything starts, so a bad file starts nothing.
  Status prepare();
  // Runs until every service ended for good, or `stop_requests` becomes
  // non-zero (graceful stop); a second request kills what is left at once.
  // Returns the exit code: 0 when no service failed for good.
  int run(const std::atomic<int>& stop_requests);

 private:
  struct Unit;
  void start(Unit& unit);
  void pump_output(std::chrono::milliseconds wait);
  void drain(Unit& unit);
  void reap();
  void exited(Unit& unit, int status);
  bool dependencies_ready(Unit& unit, std::string& blocked_on);
  void shutdown(const std::atomic<int>& stop_requests);
  void message(const std::string& text);

  ComposeProject project_;
  Variables variables_;
  LaunchOptions options_;
  std::FILE* out_;
  std::FILE* messages_;
  std::vector<std::unique_ptr<Unit>> units_;
  struct Internals;
  std::unique_ptr<Internals> internals_;
  bool stopping_ = false;
};

}  // namespace comuros::launch
