#include "comuros/task_manager/watchdog.h"

#include <algorithm>
#include <cmath>

namespace comuros::task_manager {

namespace {

// What counts as a change: pose to the centimetre, posture and other
// descriptors, load, gripper and mode. The stamp and battery do not.
std::string signature(const RobotState& state) {
  std::string out = std::to_string(std::lround(state.pose().x() * 100)) + "," +
                    std::to_string(std::lround(state.pose().y() * 100)) + "," +
                    std::to_string(std::lround(state.pose().theta() * 100)) + "|" + state.mode() + "|";
  for (const KeyValue& d : state.descriptors()) out += d.key() + "=" + d.value() + ";";
  out += "|";
  for (const std::string& c : state.carrying()) out += c + ";";
  out += "|";
  for (const std::string& h : state.holding()) out += h + ";";
  return out;
}

}  // namespace

void Watchdog::progressed(const std::string& step_id, Clock::time_point now) {
  auto found = steps_.find(step_id);
  if (found == steps_.end()) return;
  found->second.last_progress = now;
  found->second.progressed = true;
}

void Watchdog::on_status(const std::string& step_id, Clock::time_point now) { progressed(step_id, now); }

void Watchdog::on_robot_state(const RobotState& state, const Mission& mission, Clock::time_point now) {
  std::string& last = signatures_[state.robot()];
  const std::string current = signature(state);
  if (current == last) return;
  last = current;
  for (const Step& step : mission.steps()) {
    if (step.state != TASK_IN_PROGRESS) continue;
    if (std::find(step.assignees.begin(), step.assignees.end(), state.robot()) != step.assignees.end()) {
      progressed(step.id, now);
    }
  }
}

std::vector<Watchdog::Change> Watchdog::check(const Mission& mission, Clock::time_point now) {
  std::vector<Change> changes;
  if (!enabled()) return changes;
  std::map<std::string, Watched> still;
  for (const Step& step : mission.steps()) {
    if (step.state != TASK_IN_PROGRESS) continue;
    auto found = steps_.find(step.id);
    Watched watched = found != steps_.end() ? found->second : Watched{now, false, false};
    const auto quiet = std::chrono::duration_cast<std::chrono::milliseconds>(now - watched.last_progress);
    if (watched.stalled && watched.progressed) {
      watched.stalled = false;
      changes.push_back({step.id, false, quiet});
    } else if (!watched.stalled && quiet > deadline_) {
      watched.stalled = true;
      changes.push_back({step.id, true, quiet});
    }
    watched.progressed = false;
    still.emplace(step.id, watched);
  }
  steps_ = std::move(still);  // finished steps are no longer watched
  return changes;
}

std::string Watchdog::flag(const std::string& step_id) const {
  auto found = steps_.find(step_id);
  if (found == steps_.end() || !found->second.stalled) return "";
  return "stalled: no progress for more than " + std::to_string(deadline_.count() / 1000) + " s (watchdog)";
}

}  // namespace comuros::task_manager
