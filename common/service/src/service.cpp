#include "comuros/service/service.h"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "comuros/clock.h"
#include "comuros/heap_trim.h"
#include "comuros/errors.h"
#include "comuros/log.h"

namespace comuros::service {

namespace {

std::atomic<bool> stop_flag{false};

// A stop wakes the waiting threads through a pipe: write() is
// async-signal-safe (a condition variable's notify is not), so the waiters
// block in poll() instead of waking every 50 ms to look at a flag (20 idle
// wake-ups a second in every process; docs/performance.md, "Idle wake-ups,
// session 7"). The byte is never read: the pipe stays readable, so every
// waiter, now or later, returns.
int stop_pipe[2] = {-1, -1};
std::once_flag stop_pipe_once;

void open_stop_pipe() {
  std::call_once(stop_pipe_once, [] {
    if (pipe2(stop_pipe, O_CLOEXEC | O_NONBLOCK) != 0) {
      throw ConfigError(std::string("cannot create the stop pipe (pipe2: ") + std::strerror(errno) +
                        "); is the process out of file descriptors? (ulimit -n)");
    }
  });
}

void signal_stop() {
  stop_flag = true;
  const char byte = 1;
  // Non-blocking: a full pipe already wakes everyone. Nothing to do on failure.
  [[maybe_unused]] const ssize_t written = write(stop_pipe[1], &byte, 1);
}

void on_signal(int) {
  const int saved = errno;  // a signal handler must not change errno
  signal_stop();
  errno = saved;
}

}  // namespace

Service::Service(std::string name, std::string kind) : name_(std::move(name)), kind_(std::move(kind)) {
  open_stop_pipe();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  participant_ = std::make_unique<dds::Participant>(dds::ParticipantOptions::from_env(name_));
  status_writer_ = std::make_unique<dds::Writer<ServiceStatus>>(*participant_, topics::kServiceStatus);
  announce("starting");
}

Service::~Service() {
  announce("stopping");
  status_writer_->wait_for_acknowledgments(std::chrono::milliseconds(200));
}

void Service::announce(const std::string& state, const std::string& detail) {
  ServiceStatus status;
  status.name(name_);
  status.kind(kind_);
  status.pid(static_cast<int32_t>(getpid()));
  status.state(state);
  status.detail(detail);
  status.stamp(wall_now_s());
  if (Status written = status_writer_->write(status); !written) spdlog::warn("{}", written.error().message);
}

void Service::wait_for_stop() {
  pollfd readable{stop_pipe[0], POLLIN, 0};
  const auto trim_every = heap_trim_period();
  const int timeout_ms = trim_every.count() > 0 ? static_cast<int>(trim_every.count() * 1000) : -1;
  while (!stop_flag) {
    const int ready = poll(&readable, 1, timeout_ms);
    if (ready < 0 && errno != EINTR) {
      spdlog::error("waiting for a stop: poll failed ({}); stopping", std::strerror(errno));
      return;
    }
    if (ready == 0) trim_heap();  // a quiet minute on this thread: the process's free pages go back
  }
}

bool Service::stop_requested() const { return stop_flag; }

void Service::request_stop() {
  open_stop_pipe();
  signal_stop();
}

int run_main(const std::string& process_name, int (*body)(int, char**), int argc, char** argv) {
  try {
    init_logging(process_name);
    return body(argc, argv);
  } catch (const ConfigError& error) {
    std::fprintf(stderr, "%s: configuration error: %s\n", process_name.c_str(), error.what());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s\n", process_name.c_str(), error.what());
  }
  return 1;
}

}  // namespace comuros::service
