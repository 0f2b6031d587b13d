// `condition: service_healthy` without Docker health checks: a service is
// healthy once the process announced "ready" on comuros/services, which every
// executable of the project does (service::Service). Matching is by pid, so
// the launcher needs no table of compose names to DDS service names, and a
// restarted service is healthy only after its new process is ready.
#pragma once

#include <sys/types.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "comuros/dds/participant.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"

namespace comuros::launch {

class ReadinessWatch {
 public:
  // True once the process `pid` announced "ready" on the given domain and
  // partition (a participant per domain/partition, made on first use).
  bool ready(pid_t pid, int domain_id, const std::string& partition);

 private:
  struct Watch {
    std::unique_ptr<dds::Participant> participant;
    std::unique_ptr<dds::Reader<ServiceStatus>> reader;
  };
  Watch& watch_for(int domain_id, const std::string& partition);

  std::mutex mutex_;
  std::map<pid_t, std::string> state_by_pid_;  // latest announced state of each process
  std::map<std::pair<int, std::string>, Watch> watches_;
};

}  // namespace comuros::launch
