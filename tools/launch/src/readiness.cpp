#include "comuros/launch/readiness.h"

namespace comuros::launch {

ReadinessWatch::Watch& ReadinessWatch::watch_for(int domain_id, const std::string& partition) {
  const auto key = std::make_pair(domain_id, partition);
  auto found = watches_.find(key);
  if (found != watches_.end()) return found->second;
  // Transports and discovery as the services have them (environment, profiles file).
  dds::ParticipantOptions options = dds::ParticipantOptions::from_env("comuros-launch");
  options.domain_id = domain_id;
  options.partition = partition;
  Watch watch;
  watch.participant = std::make_unique<dds::Participant>(options);
  watch.reader = std::make_unique<dds::Reader<ServiceStatus>>(
      *watch.participant, topics::kServiceStatus, [this](const ServiceStatus& status) {
        std::lock_guard<std::mutex> lock(mutex_);
        state_by_pid_[static_cast<pid_t>(status.pid())] = status.state();
      });
  return watches_.emplace(key, std::move(watch)).first->second;
}

bool ReadinessWatch::ready(pid_t pid, int domain_id, const std::string& partition) {
  watch_for(domain_id, partition);
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = state_by_pid_.find(pid);
  return found != state_by_pid_.end() && found->second == "ready";
}

}  // namespace comuros::launch
