#include "comuros/dds/instance_writers.h"

namespace comuros::dds {

void InstanceWriters::wrote(const HandleBytes& instance, const HandleBytes& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  writers_of_[instance].insert(writer);
}

void InstanceWriters::forget(const HandleBytes& instance) {
  std::lock_guard<std::mutex> lock(mutex_);
  writers_of_.erase(instance);
}

std::vector<HandleBytes> InstanceWriters::writer_lost(const HandleBytes& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<HandleBytes> gone;
  for (auto it = writers_of_.begin(); it != writers_of_.end();) {
    if (it->second.erase(writer) > 0 && it->second.empty()) {
      gone.push_back(it->first);
      it = writers_of_.erase(it);
    } else {
      ++it;
    }
  }
  return gone;
}

}  // namespace comuros::dds
