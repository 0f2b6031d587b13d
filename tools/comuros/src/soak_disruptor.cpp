#include "soak_disruptor.h"

#include <signal.h>

#include <chrono>
#include <cstdio>

#include "comuros/clock.h"
#include "comuros/ids.h"

namespace comuros::cli {

using namespace std::chrono_literals;

SoakDisruptor::SoakDisruptor(const SoakConfig& config, unsigned long long seed, process::ProcessGroup& group,
                             std::map<std::string, process::ChildSpec> specs, ProcessIncarnations& incarnations,
                             const MissionObserver& observer, dds::Writer<RawEvent>& raw_events,
                             std::function<double()> now_s, const std::atomic<int>& round)
    : config_(config),
      group_(group),
      specs_(std::move(specs)),
      incarnations_(incarnations),
      observer_(observer),
      raw_events_(raw_events),
      now_s_(std::move(now_s)),
      round_(round),
      rng_(seed) {
  for (const auto& [name, spec] : specs_) log_names_[name] = spec.name;
}

SoakDisruptor::~SoakDisruptor() { stop(); }

void SoakDisruptor::start() { thread_ = std::thread([this] { run(); }); }

void SoakDisruptor::stop() {
  stopping_ = true;
  if (thread_.joinable()) thread_.join();
  // A frozen process must run again to be stopped with SIGTERM like the rest.
  for (pid_t pid : frozen_) ::kill(pid, SIGCONT);
  frozen_.clear();
}

std::vector<DisruptionRecord> SoakDisruptor::records() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return records_;
}

void SoakDisruptor::note(DisruptionRecord record) {
  std::fprintf(stderr, "comuros soak: [%7.1f s, round %d] %s %s%s%s\n", record.t_s, record.round, record.kind.c_str(),
               record.process.c_str(), record.detail.empty() ? "" : ": ", record.detail.c_str());
  std::lock_guard<std::mutex> lock(mutex_);
  records_.push_back(std::move(record));
}

bool SoakDisruptor::sleep_s(double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (stopping_) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

std::string SoakDisruptor::resolve(const std::string& pattern) {
  if (pattern.size() < 2 || pattern.compare(pattern.size() - 2, 2, "/*") != 0) return pattern;
  const std::string prefix = pattern.substr(0, pattern.size() - 1);
  std::vector<std::string> matching;
  for (const auto& [name, spec] : specs_) {
    if (name.rfind(prefix, 0) == 0) matching.push_back(name);
  }
  if (matching.empty()) return pattern;
  std::uniform_int_distribution<size_t> pick(0, matching.size() - 1);
  return matching[pick(rng_)];
}

void SoakDisruptor::run() {
  if (config_.faults.empty() || config_.disrupt_every_s <= 0.0) {
    // No faults: still watch for children that end on their own.
    while (!stopping_) {
      for (const auto& [name, status] : group_.reap()) restart_exited(name, status);
      std::this_thread::sleep_for(100ms);
    }
    return;
  }
  std::uniform_real_distribution<double> gap(0.5 * config_.disrupt_every_s, 1.5 * config_.disrupt_every_s);
  std::uniform_int_distribution<size_t> which(0, config_.faults.size() - 1);
  double next_at = now_s_() + (config_.first_disruption_s > 0.0 ? config_.first_disruption_s : gap(rng_));
  while (!stopping_) {
    for (const auto& [name, status] : group_.reap()) restart_exited(name, status);
    if (now_s_() >= next_at) {
      inject(config_.faults[which(rng_)]);
      next_at = now_s_() + gap(rng_);
    }
    std::this_thread::sleep_for(100ms);
  }
}

void SoakDisruptor::inject(const SoakFault& fault) {
  if (fault.kind == "event") {
    RawEvent event;
    event.id(unique_id("soak-event"));
    event.source(fault.source);
    event.text(fault.text);
    event.stamp(wall_now_s());
    const Status written = raw_events_.write(event);
    note({now_s_(), round_.load(), "event", fault.source, -1, -1, 0.0, written.has_value(), 0.0,
          "'" + fault.text + "'" + (written ? "" : " NOT written: " + written.error().message)});
    return;
  }
  const std::string name = resolve(fault.process);
  if (specs_.count(name) == 0) {
    note({now_s_(), round_.load(), fault.kind, name, -1, -1, 0.0, false, 0.0, "no such process in this system"});
    return;
  }
  if (fault.kind == "kill") {
    kill_and_restart(name, fault);
    return;
  }
  // freeze: the process stays, alive but silent, until the end of the run.
  const auto pid = incarnations_.pid_of(name);
  if (!pid) return;
  ::kill(*pid, SIGSTOP);
  frozen_.push_back(*pid);
  note({now_s_(), round_.load(), "freeze", name, *pid, -1, 0.0, false, 0.0, "SIGSTOP, not resumed"});
}

bool SoakDisruptor::wait_for_chat(const std::string& text, double since_wall_s, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                             std::chrono::duration<double>(timeout_s));
  while (std::chrono::steady_clock::now() < until && !stopping_) {
    for (const ChatRecord& record : observer_.chat()) {
      if (record.stamp >= since_wall_s && record.text.find(text) != std::string::npos) return true;
    }
    std::this_thread::sleep_for(100ms);
  }
  return false;
}

void SoakDisruptor::kill_and_restart(const std::string& name, const SoakFault& fault) {
  const double restart_after_s = fault.restart_after_s;
  const auto pid = incarnations_.pid_of(name);
  if (!pid) return;
  const double killed_wall_s = wall_now_s();
  DisruptionRecord record{now_s_(), round_.load(), "kill", name, *pid, -1, restart_after_s, false, 0.0, ""};
  const double fault_at = record.t_s;
  ::kill(*pid, SIGKILL);
  // Reaped before it is started again (the crash harness's order); others that exited meanwhile are restarted too.
  bool reaped = false;
  std::vector<std::pair<std::string, int>> others;
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (!reaped && std::chrono::steady_clock::now() < until) {
    for (const auto& exited : group_.reap()) {
      if (exited.first == log_names_[name]) reaped = true;
      else others.push_back(exited);
    }
    if (!reaped) std::this_thread::sleep_for(10ms);
  }
  incarnations_.ended(name, now_s_());
  if (!reaped) record.detail = "not reaped within 10 s; ";
  if (!fault.restart_after_chat.empty()) {
    std::string text = fault.restart_after_chat;
    const auto slash = name.find('/');
    if (const auto at = text.find("{robot}"); at != std::string::npos && slash != std::string::npos) {
      text.replace(at, 7, name.substr(slash + 1));
    }
    const bool seen = wait_for_chat(text, killed_wall_s - 0.5, fault.restart_after_chat_timeout_s);
    record.detail += (seen ? "chat said '" : "chat did not say '") + text + "' (" +
                     std::to_string(static_cast<int>(wall_now_s() - killed_wall_s)) + " s); ";
  }
  if (!sleep_s(restart_after_s)) {
    record.detail += "the run ended before the restart";
    record.recovered = false;
    record.cut_off = true;
    note(record);
    return;
  }
  record.recovered = restart(name, record, fault_at);
  note(record);
  for (const auto& [other, status] : others) restart_exited(other, status);
}

void SoakDisruptor::restart_exited(const std::string& log_name, int status) {
  std::string name;
  for (const auto& [service, current] : log_names_) {
    if (current == log_name) name = service;
  }
  if (name.empty() || stopping_) return;
  DisruptionRecord record{now_s_(), round_.load(), "exited", name, incarnations_.pid_of(name).value_or(-1), -1, 0.0, false,
                          0.0, "ended on its own (wait status " + std::to_string(status) + "), started again; "};
  incarnations_.ended(name, record.t_s);
  record.recovered = restart(name, record, record.t_s);
  note(record);
}

bool SoakDisruptor::restart(const std::string& name, DisruptionRecord& record, double fault_at_s) {
  process::ChildSpec again = specs_[name];
  again.name = name + "#" + std::to_string(++restarts_[name]);
  auto started = group_.start(again);
  if (!started) {
    record.detail += "restart failed: " + started.error().message;
    return false;
  }
  log_names_[name] = again.name;
  record.new_pid = started->pid;
  incarnations_.started(name, started->pid, now_s_());
  const auto until = std::chrono::steady_clock::now() + 30s;
  while (!observer_.ready_with_pid(name, started->pid)) {
    if (std::chrono::steady_clock::now() >= until) {
      record.detail += "restarted (pid " + std::to_string(started->pid) + ") but not ready within 30 s";
      return false;
    }
    if (stopping_) {
      record.detail += "the run ended before it was ready";
      record.cut_off = true;
      return false;
    }
    std::this_thread::sleep_for(20ms);
  }
  record.ready_after_s = now_s_() - fault_at_s;
  char text[160];
  std::snprintf(text, sizeof text, "pid %d -> %d, ready %.1f s after the fault", record.pid, record.new_pid,
                record.ready_after_s);
  record.detail += text;
  return true;
}

}  // namespace comuros::cli
