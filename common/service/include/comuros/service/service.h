// What every executable of the system does at start and stop: logging, the
// DDS participant from COMUROS_* environment, announcing itself on
// comuros/services, and a clean stop on SIGINT/SIGTERM.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>

#include "comuros/dds/participant.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"

namespace comuros::service {

class Service {
 public:
  // `name` is unique in the system (e.g. "robot-agent/waffle"); `kind` the executable's role.
  Service(std::string name, std::string kind);
  ~Service();  // announces "stopping"
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  dds::Participant& participant() { return *participant_; }
  const std::string& name() const { return name_; }

  void announce(const std::string& state, const std::string& detail = "");  // starting | ready | stopping
  // Blocks until SIGINT/SIGTERM or request_stop(); meanwhile trims the heap every
  // heap_trim_period() (heap_trim.h).
  void wait_for_stop();
  bool stop_requested() const;
  static void request_stop();

 private:
  std::string name_;
  std::string kind_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<ServiceStatus>> status_writer_;
};

// Runs `body` and turns escaped exceptions into a clear message and exit code 1.
int run_main(const std::string& process_name, int (*body)(int, char**), int argc, char** argv);

}  // namespace comuros::service
