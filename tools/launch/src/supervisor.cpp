#include "comuros/launch/supervisor.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <optional>
#include <set>

#include "comuros/launch/child_process.h"
#include "comuros/launch/output_prefixer.h"
#include "comuros/launch/program.h"
#include "comuros/launch/readiness.h"
#include "comuros/text.h"

namespace comuros::launch {

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

std::string seconds_text(milliseconds ms) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.1f s", static_cast<double>(ms.count()) / 1000.0);
  return buffer;
}

}  // namespace

enum class Phase { kWaiting, kRunning, kBackoff, kDone };

struct Supervisor::Unit {
  Unit(const ServiceSpec& s, RestartLimits limits) : spec(s), tracker(s.restart, limits) {}

  const ServiceSpec& spec;
  ChildCommand command;
  RestartTracker tracker;
  Phase phase = Phase::kWaiting;
  std::optional<ChildProcess> process;
  Clock::time_point started_at{};
  Clock::time_point restart_at{};
  Clock::time_point waiting_since{};
  Clock::time_point stop_deadline{};
  bool ever_started = false;
  bool succeeded = false;   // when kDone: ended well
  int domain_id = 0;        // for readiness on DDS
  std::string partition;
  std::string blocked_reported;  // last "waiting for" message, printed once
};

struct Supervisor::Internals {
  explicit Internals(std::FILE* out, bool color) : prefixer(out, color) {}
  OutputPrefixer prefixer;
  ReadinessWatch readiness;
};

Supervisor::Supervisor(ComposeProject project, Variables variables, LaunchOptions options, std::FILE* out,
                       std::FILE* messages)
    : project_(std::move(project)),
      variables_(std::move(variables)),
      options_(std::move(options)),
      out_(out),
      messages_(messages),
      internals_(std::make_unique<Internals>(out, options_.color)) {}

Supervisor::~Supervisor() {
  // Never leave a child behind, whatever path got us here.
  for (auto& unit : units_) {
    if (unit->process) {
      unit->process->signal(SIGKILL);
      waitpid(unit->process->pid(), nullptr, 0);
    }
  }
}

void Supervisor::message(const std::string& text) {
  std::fprintf(messages_, "comuros launch: %s\n", text.c_str());
  std::fflush(messages_);
}

Status Supervisor::prepare() {
  const std::string where = project_.file.string();
  std::vector<const ServiceSpec*> chosen;
  if (!options_.only.empty()) {
    for (const std::string& name : options_.only) {
      const ServiceSpec* spec = project_.find(name);
      if (spec == nullptr) {
        return make_error(ErrorCode::kInvalidArgument, "--only " + name + ": " + where + " has no such service (services: " +
                                                           text::join(project_.names(), ", ") + ")");
      }
      if (std::find(chosen.begin(), chosen.end(), spec) == chosen.end()) chosen.push_back(spec);
    }
  } else {
    const auto active_text = variables_.get("COMPOSE_PROFILES").value_or("");
    std::set<std::string> active;
    for (const std::string& profile : text::split(active_text, ',')) active.insert(text::trim(profile));
    for (const ServiceSpec& spec : project_.services) {
      const bool enabled = spec.profiles.empty() || std::any_of(spec.profiles.begin(), spec.profiles.end(),
                                                                [&](const std::string& p) { return active.count(p) != 0; });
      if (enabled) chosen.push_back(&spec);
    }
  }
  if (chosen.empty()) return make_error(ErrorCode::kInvalidArgument, where + ": no service to start (all have inactive profiles)");
  std::sort(chosen.begin(), chosen.end(), [](const ServiceSpec* a, const ServiceSpec* b) { return a->line < b->line; });

  const auto base_environment = current_environment();
  for (const ServiceSpec* spec : chosen) {
    auto unit = std::make_unique<Unit>(*spec, options_.limits);
    auto program = resolve_program(spec->command.front(), options_.bin_dir);
    if (!program) {
      return make_error(ErrorCode::kInvalidArgument, where + ":" + std::to_string(spec->line) + ": services." + spec->name +
                                                         ".command[0]: " + program.error().message);
    }
    unit->command.program = *program;
    unit->command.args.assign(spec->command.begin() + 1, spec->command.end());
    unit->command.environment = base_environment;
    for (const auto& [key, value] : variables_.overrides()) unit->command.environment[key] = value;
    for (const auto& [key, value] : spec->environment) unit->command.environment[key] = value;
    unit->command.working_dir = spec->working_dir;
    const std::string domain = unit->command.environment.count("COMUROS_DOMAIN") != 0
                                   ? unit->command.environment["COMUROS_DOMAIN"] : "0";
    char* end = nullptr;
    const long parsed = std::strtol(domain.c_str(), &end, 10);
    if (domain.empty() || *end != '\0' || parsed < 0 || parsed > 232) {
      return make_error(ErrorCode::kInvalidArgument, where + ":" + std::to_string(spec->line) + ": services." + spec->name +
                                                         ": COMUROS_DOMAIN='" + domain + "' is not a domain id (0-232)");
    }
    unit->domain_id = static_cast<int>(parsed);
    unit->partition = unit->command.environment.count("COMUROS_PARTITION") != 0
                          ? unit->command.environment["COMUROS_PARTITION"] : "";
    internals_->prefixer.add(spec->name);
    units_.push_back(std::move(unit));
  }
  for (const auto& unit : units_) {
    for (const Dependency& dependency : unit->spec.depends_on) {
      const bool selected = std::any_of(units_.begin(), units_.end(),
                                        [&](const auto& other) { return other->spec.name == dependency.service; });
      if (!selected) {
        message(unit->spec.name + " depends on " + dependency.service + ", which is not selected: assuming it runs elsewhere");
      }
    }
  }
  for (const std::string& warning : project_.warnings) message("warning: " + where + ": " + warning);
  return {};
}

bool Supervisor::dependencies_ready(Unit& unit, std::string& blocked_on) {
  for (const Dependency& dependency : unit.spec.depends_on) {
    Unit* target = nullptr;
    for (auto& other : units_) {
      if (other->spec.name == dependency.service) target = other.get();
    }
    if (target == nullptr) continue;  // not selected: runs elsewhere
    bool ready = false;
    bool impossible = false;
    switch (dependency.condition) {
      case DependCondition::kStarted:
        ready = target->ever_started;
        impossible = target->phase == Phase::kDone && !target->ever_started;
        break;
      case DependCondition::kHealthy:
        ready = target->phase == Phase::kRunning &&
                internals_->readiness.ready(target->process->pid(), target->domain_id, target->partition);
        impossible = target->phase == Phase::kDone;
        break;
      case DependCondition::kCompletedSuccessfully:
        ready = target->phase == Phase::kDone && target->succeeded;
        impossible = target->phase == Phase::kDone && !target->succeeded;
        break;
    }
    if (impossible) {
      blocked_on = "!" + dependency.service + " (" + to_string(dependency.condition) + ") ended without meeting it";
      return false;
    }
    if (!ready) {
      blocked_on = dependency.service + " (" + to_string(dependency.condition) + ")";
      return false;
    }
  }
  return true;
}

void Supervisor::start(Unit& unit) {
  auto child = ChildProcess::spawn(unit.command);
  if (!child) {
    message(unit.spec.name + ": cannot start: " + child.error().message);
    unit.phase = Phase::kDone;
    unit.succeeded = false;
    return;
  }
  unit.process.emplace(std::move(*child));
  unit.phase = Phase::kRunning;
  unit.started_at = Clock::now();
  unit.ever_started = true;
  message("started " + unit.spec.name + " (pid " + std::to_string(unit.process->pid()) + ")");
}

void Supervisor::drain(Unit& unit) {
  if (!unit.process || unit.process->output_fd() < 0) return;
  char buffer[8192];
  while (true) {
    const ssize_t count = read(unit.process->output_fd(), buffer, sizeof(buffer));
    if (count > 0) {
      internals_->prefixer.feed(unit.spec.name, std::string_view(buffer, static_cast<size_t>(count)));
      continue;
    }
    if (count == 0) {
      internals_->prefixer.flush(unit.spec.name);
      unit.process->close_output();
    } else if (errno == EINTR) {
      continue;
    }
    return;  // EAGAIN: nothing more for now
  }
}

void Supervisor::pump_output(milliseconds wait) {
  std::vector<pollfd> fds;
  std::vector<Unit*> owners;
  for (auto& unit : units_) {
    if (unit->process && unit->process->output_fd() >= 0) {
      fds.push_back({unit->process->output_fd(), POLLIN, 0});
      owners.push_back(unit.get());
    }
  }
  if (fds.empty()) {
    usleep(static_cast<useconds_t>(wait.count() * 1000));
    return;
  }
  if (poll(fds.data(), fds.size(), static_cast<int>(wait.count())) <= 0) return;
  for (size_t i = 0; i < fds.size(); ++i) {
    if (fds[i].revents != 0) drain(*owners[i]);
  }
}

void Supervisor::exited(Unit& unit, int status) {
  drain(unit);
  internals_->prefixer.flush(unit.spec.name);
  const auto ran_for = std::chrono::duration_cast<milliseconds>(Clock::now() - unit.started_at);
  unit.process.reset();
  if (stopping_) {
    message(unit.spec.name + " stopped (" + describe_exit(status) + ")");
    unit.phase = Phase::kDone;
    unit.succeeded = true;  // asked to stop: however it ended, it did not fail
    return;
  }
  const RestartDecision decision = unit.tracker.exited(status, ran_for);
  if (decision.restart) {
    message(unit.spec.name + " " + describe_exit(status) + "; restarting in " + seconds_text(decision.delay) + " (" +
            decision.reason + ", " + std::to_string(decision.attempt) + "/" + std::to_string(decision.limit) + ")");
    unit.phase = Phase::kBackoff;
    unit.restart_at = Clock::now() + decision.delay;
    return;
  }
  unit.phase = Phase::kDone;
  unit.succeeded = exited_successfully(status);
  message(unit.spec.name + " " + describe_exit(status) + "; not restarted: " + decision.reason);
}

void Supervisor::reap() {
  for (auto& unit : units_) {
    if (!unit->process) continue;
    int status = 0;
    const pid_t done = waitpid(unit->process->pid(), &status, WNOHANG);
    if (done == unit->process->pid()) exited(*unit, status);
  }
}

void Supervisor::shutdown(const std::atomic<int>& stop_requests) {
  stopping_ = true;
  const auto now = Clock::now();
  int running = 0;
  for (auto& unit : units_) {
    if (unit->phase == Phase::kWaiting || unit->phase == Phase::kBackoff) {
      unit->phase = Phase::kDone;  // it would have started or restarted: not a failure
      unit->succeeded = true;
    }
    if (!unit->process) continue;
    ++running;
    unit->process->signal(unit->spec.stop_signal);
    unit->stop_deadline = now + unit->spec.stop_grace_period;
  }
  if (running > 0) message("stopping " + std::to_string(running) + " services (Ctrl-C again kills them at once)");
  while (std::any_of(units_.begin(), units_.end(), [](const auto& unit) { return unit->process.has_value(); })) {
    pump_output(milliseconds(20));
    reap();
    const bool kill_now = stop_requests.load() >= 2;
    for (auto& unit : units_) {
      if (!unit->process) continue;
      if (kill_now || Clock::now() >= unit->stop_deadline) {
        if (!kill_now) {
          message(unit->spec.name + " did not stop within " + seconds_text(unit->spec.stop_grace_period) + "; killing it");
        }
        unit->process->signal(SIGKILL);
        unit->stop_deadline = Clock::time_point::max();
      }
    }
  }
}

int Supervisor::run(const std::atomic<int>& stop_requests) {
  const auto begin = Clock::now();
  for (auto& unit : units_) unit->waiting_since = begin;
  while (stop_requests.load() == 0) {
    const auto now = Clock::now();
    for (auto& unit : units_) {
      if (unit->phase == Phase::kBackoff && now >= unit->restart_at) start(*unit);
      if (unit->phase != Phase::kWaiting) continue;
      std::string blocked_on;
      if (dependencies_ready(*unit, blocked_on)) {
        start(*unit);
      } else if (blocked_on.front() == '!') {
        message(unit->spec.name + " not started: " + blocked_on.substr(1));
        unit->phase = Phase::kDone;
        unit->succeeded = false;
      } else if (now - unit->waiting_since > options_.dependency_timeout) {
        message(unit->spec.name + " not started: still waiting for " + blocked_on + " after " +
                seconds_text(options_.dependency_timeout));
        unit->phase = Phase::kDone;
        unit->succeeded = false;
      } else if (blocked_on != unit->blocked_reported) {
        message(unit->spec.name + " waits for " + blocked_on);
        unit->blocked_reported = blocked_on;
      }
    }
    pump_output(milliseconds(50));
    reap();
    const bool active = std::any_of(units_.begin(), units_.end(), [](const auto& unit) { return unit->phase != Phase::kDone; });
    if (!active) {
      message("every service has ended");
      break;
    }
  }
  shutdown(stop_requests);
  const bool all_well = std::all_of(units_.begin(), units_.end(), [](const auto& unit) { return unit->succeeded; });
  return all_well ? 0 : 1;
}

}  // namespace comuros::launch
