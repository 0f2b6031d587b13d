#include "comuros/driver_sim/port.h"
#include "comuros/driver_sim/formation_port.h"

namespace comuros::driver_sim {

void WorldPort::update(const WorldState& state) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = state;
  }
  updated_.notify_all();
}

std::optional<WorldState> WorldPort::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

std::optional<WorldState> WorldPort::wait_newer(double after, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  const bool got = updated_.wait_for(lock, timeout, [&] { return latest_ && latest_->sim_time() > after; });
  if (!got) return std::nullopt;
  return latest_;
}

const EntityState* find_entity(const WorldState& state, const std::string& name) {
  for (const EntityState& entity : state.entities()) {
    if (entity.name() == name) return &entity;
  }
  return nullptr;
}

}  // namespace comuros::driver_sim

namespace comuros::driver_sim {

void FormationPort::update(const FormationState& state) {
  std::lock_guard<std::mutex> lock(mutex_);
  states_[{state.team(), state.robot()}] = state;
}

std::optional<FormationState> FormationPort::latest(const std::string& team, const std::string& robot) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto found = states_.find({team, robot});
  if (found == states_.end()) return std::nullopt;
  return found->second;
}

}  // namespace comuros::driver_sim
