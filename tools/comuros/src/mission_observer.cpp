#include "mission_observer.h"

#include <cmath>
#include <sstream>

#include "comuros/dds/names.h"
#include "comuros/task_manager/brain.h"

namespace comuros::cli {

MissionObserver::MissionObserver(dds::Participant& participant, std::function<void(const ChatMessage&)> on_chat)
    : on_chat_(std::move(on_chat)),
      services_reader_(participant, topics::kServiceStatus,
                       [this](const ServiceStatus& s) {
                         std::lock_guard<std::mutex> lock(mutex_);
                         services_[s.name()] = s.state();
                         if (s.state() == "ready") ready_pids_[s.name()].insert(s.pid());
                       }),
      robots_reader_(participant, topics::kRobotState,
                     [this](const RobotState& s) {
                       std::lock_guard<std::mutex> lock(mutex_);
                       robots_[s.robot()] = s;
                     }),
      plan_reader_(participant, topics::kPlan,
                   [this](const Plan& p) { on_plan(p); }),
      world_reader_(participant, topics::kWorldState,
                    [this](const WorldState& w) {
                      std::lock_guard<std::mutex> lock(mutex_);
                      world_ = w;
                    }),
      chat_reader_(participant, topics::kChat, [this](const ChatMessage& m) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (!chat_ids_.insert(m.id()).second) return;
          chat_.push_back({m.stamp(), to_string(m.role()), m.source(), m.text(), m.ref()});
        }
        if (on_chat_) on_chat_(m);
      }),
      classified_reader_(participant, topics::kClassifiedEvent, [this](const ClassifiedEvent& e) {
        std::lock_guard<std::mutex> lock(mutex_);
        classified_.push_back(e);
      }) {}

std::set<std::string> MissionObserver::ready_services() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::set<std::string> ready;
  for (const auto& [name, state] : services_) {
    if (state == "ready") ready.insert(name);
  }
  return ready;
}

bool MissionObserver::ready_with_pid(const std::string& name, long pid) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = ready_pids_.find(name);
  return found != ready_pids_.end() && found->second.count(pid) > 0;
}

std::set<std::string> MissionObserver::robots_with_state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::set<std::string> names;
  for (const auto& [name, state] : robots_) names.insert(name);
  return names;
}

std::map<std::string, RobotState> MissionObserver::robots() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return robots_;
}

std::vector<ClassifiedEvent> MissionObserver::classified_events() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return classified_;
}

void MissionObserver::on_plan(const Plan& p) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (plan_ && p.revision() < plan_->revision()) return;
  if (plan_) {
    std::set<std::string> live;
    for (const PlanGoal& goal : p.goals()) live.insert(goal.id());
    std::set<std::string> leaving;
    for (const PlanGoal& goal : plan_->goals()) {
      if (live.count(goal.id()) == 0 && p.retired_goals() > 0) {
        leaving.insert(goal.id());
        retired_goals_.push_back(goal);
      }
    }
    for (const PlanStep& step : plan_->steps()) {
      if (leaving.count(step.goal()) > 0) retired_steps_.push_back(step);
    }
  }
  for (const PlanGoal& goal : p.goals()) {
    std::vector<std::string>& seen = classifications_[goal.id()];
    if (seen.empty() || seen.back() != goal.classification()) seen.push_back(goal.classification());
  }
  plan_ = p;
}

std::vector<std::string> MissionObserver::classifications_of(const std::string& goal_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = classifications_.find(goal_id);
  return found == classifications_.end() ? std::vector<std::string>{} : found->second;
}

std::optional<Plan> MissionObserver::plan() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!plan_ || retired_goals_.empty()) return plan_;
  Plan merged = *plan_;
  merged.goals().insert(merged.goals().begin(), retired_goals_.begin(), retired_goals_.end());
  merged.steps().insert(merged.steps().begin(), retired_steps_.begin(), retired_steps_.end());
  return merged;
}

std::optional<Plan> MissionObserver::live_plan() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return plan_;
}

std::optional<WorldState> MissionObserver::world() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return world_;
}

std::vector<ChatRecord> MissionObserver::chat() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return chat_;
}

std::optional<ChatRecord> MissionObserver::planning_failure() const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const ChatRecord& record : chat_) {
    if (record.role == "task_manager" && task_manager::is_planning_failure(record.text)) return record;
  }
  return std::nullopt;
}

std::vector<PlanGoal> MissionObserver::goals_of(const std::string& command_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<PlanGoal> goals;
  if (!plan_) return goals;
  for (const PlanGoal& goal : retired_goals_) {
    if (goal.origin() == command_id) goals.push_back(goal);
  }
  for (const PlanGoal& goal : plan_->goals()) {
    if (goal.origin() == command_id) goals.push_back(goal);
  }
  return goals;
}

std::vector<std::string> MissionObserver::failed_checks(const scenario::Scenario& scenario) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> failed;
  if (!world_) {
    failed.push_back("no world state received");
    return failed;
  }
  const auto entity = [&](const std::string& name) -> const EntityState* {
    for (const EntityState& e : world_->entities()) {
      if (e.name() == name) return &e;
    }
    return nullptr;
  };
  for (const scenario::SuccessCheck& check : scenario.success) {
    std::ostringstream what;
    if (check.kind == "object_on") {
      const EntityState* object = entity(check.object);
      if (object == nullptr || object->support() != check.robot) {
        what << check.object << " is not on " << check.robot << " (it is on "
             << (object ? object->support() : std::string("?")) << ")";
        failed.push_back(what.str());
      }
    } else if (check.kind == "object_near") {
      const EntityState* object = entity(check.object);
      const EntityState* target = check.point ? nullptr : entity(check.entity);
      const double x = check.point ? (*check.point)[0] : (target ? target->x() : 1e9);
      const double y = check.point ? (*check.point)[1] : (target ? target->y() : 1e9);
      const double distance = object ? std::hypot(object->x() - x, object->y() - y) : 1e9;
      // Left there: on the floor, a place or in a container, not still on or in a robot.
      const EntityState* support = object ? entity(object->support()) : nullptr;
      const bool left = object != nullptr && object->support().rfind("held:", 0) != 0 &&
                        (support == nullptr || support->kind() != "robot");
      if (!left || distance > check.tolerance_m) {
        what << check.object << " was not left at " << (check.point ? "the goal point" : check.entity) << " ("
             << (object ? "on " + object->support() + ", " + std::to_string(distance) + " m away" : std::string("unknown"))
             << "; tolerance " << check.tolerance_m << " m)";
        failed.push_back(what.str());
      }
    } else if (check.kind == "robot_near") {
      const EntityState* robot = entity(check.robot);
      double x = 0.0;
      double y = 0.0;
      if (check.point) {
        x = (*check.point)[0];
        y = (*check.point)[1];
      } else if (const EntityState* target = entity(check.entity)) {
        x = target->x();
        y = target->y();
      }
      const double distance = robot ? std::hypot(robot->x() - x, robot->y() - y) : 1e9;
      if (distance > check.tolerance_m) {
        what << check.robot << " is " << distance << " m from " << (check.point ? "the goal point" : check.entity)
             << " (tolerance " << check.tolerance_m << " m)";
        failed.push_back(what.str());
      }
    }
  }
  return failed;
}

}  // namespace comuros::cli
