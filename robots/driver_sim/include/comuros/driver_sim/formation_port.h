// The formation channel of a team member's driver: publishes this robot's
// FormationState and keeps the latest one of every member. The DDS
// implementation (node.cpp) uses comuros/formation/state; tests may connect
// drivers in-process.
#pragma once

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "comuros/dds/types.h"

namespace comuros::driver_sim {

class FormationPort {
 public:
  virtual ~FormationPort() = default;
  virtual void publish(const FormationState& state) = 0;
  // Feed every received state here (including this robot's own, if it comes back).
  void update(const FormationState& state);
  std::optional<FormationState> latest(const std::string& team, const std::string& robot) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, std::string>, FormationState> states_;
};

}  // namespace comuros::driver_sim
