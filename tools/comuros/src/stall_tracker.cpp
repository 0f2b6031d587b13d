#include "stall_tracker.h"

namespace comuros::cli {

void StallTracker::observe(const Plan& plan, int round, double t_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, bool> flagged_now;
  for (const PlanStep& step : plan.steps()) {
    const bool stalled = step.detail().rfind("stalled:", 0) == 0;
    if (!stalled) continue;
    flagged_now[step.id()] = true;
    auto open = open_.find(step.id());
    if (open == open_.end()) {
      std::string robots;
      for (const std::string& r : step.assignees()) robots += (robots.empty() ? "" : ",") + r;
      open_[step.id()] = found_.size();
      found_.push_back({"watchdog", round, step.id(), robots, step.task(), t_s, watchdog_s_, false});
    } else {
      StuckTask& task = found_[open->second];
      task.stuck_s = watchdog_s_ + (t_s - task.since_s);
    }
  }
  // A flag that went away: the step moved again (or ended).
  for (auto open = open_.begin(); open != open_.end();) {
    if (flagged_now.count(open->first) == 0) {
      found_[open->second].cleared = true;
      open = open_.erase(open);
    } else {
      ++open;
    }
  }
}

void StallTracker::round_timed_out(int round, const std::string& what, double since_s, double t_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  found_.push_back({"round-timeout", round, "", "", what, since_s, t_s - since_s, false});
}

std::vector<StuckTask> StallTracker::stuck() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return found_;
}

}  // namespace comuros::cli
