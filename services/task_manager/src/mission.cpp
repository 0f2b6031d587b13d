#include "comuros/task_manager/mission.h"

#include <algorithm>

namespace comuros::task_manager {

bool is_terminal(TaskState state) {
  return state == TASK_COMPLETED || state == TASK_FAILED || state == TASK_CANCELLED || state == TASK_INTERRUPTED;
}

std::vector<std::string> Mission::apply(const ProposedPlan& plan, const std::string& origin, bool supersede) {
  if (supersede) {
    for (Step& step : steps_) {
      if (!step.dispatched && step.state == TASK_PENDING) {
        step.state = TASK_CANCELLED;
        step.detail = "superseded by a new plan";
      }
    }
  }
  for (const std::string& id : plan.cancel_goals) {
    Goal* cancelled = find_goal(id);
    if (cancelled == nullptr) continue;
    cancelled->cancelled = true;
    for (Step& step : steps_) {
      if (step.goal == id && !is_terminal(step.state) && step.kind != STEP_STOP) {
        if (!step.dispatched) step.state = TASK_CANCELLED;
        step.detail = "cancelled: the user no longer wants goal " + id;
      }
    }
  }
  std::map<std::string, std::string> goal_ids;  // proposed -> mission
  for (const ProposedGoal& proposed : plan.goals) {
    if (Goal* existing = find_goal(proposed.id)) {
      // A command that replans an existing goal ("help survivor_3 first") gives it
      // new steps: its steps of earlier plans that never started are replaced.
      const bool replanned = !supersede && std::any_of(plan.steps.begin(), plan.steps.end(), [&](const ProposedStep& s) {
        return s.goal == proposed.id || s.resumes == proposed.id;
      });
      for (Step& step : steps_) {
        if (supersede && step.goal == existing->id && step.state == TASK_FAILED) {
          step.state = TASK_CANCELLED;
          step.detail = "failed (" + step.detail + "); replaced by a new plan";
        }
        if (replanned && step.goal == existing->id && !step.dispatched && step.state == TASK_PENDING) {
          step.state = TASK_CANCELLED;
          step.detail = "superseded by a new plan";
        }
      }
      goal_ids[proposed.id] = proposed.id;  // an existing goal, replanned: its class may change
      if (!proposed.classification.empty()) existing->classification = proposed.classification;
      // Infeasible when asked (its robot was away), feasible now: its new steps decide its state.
      existing->infeasible = existing->infeasible && existing->classification == "infeasible";
      existing->reason = proposed.reason;
      continue;
    }
    Goal added;
    added.id = "g" + std::to_string(next_goal_++);
    added.text = proposed.text;
    added.classification = proposed.classification;
    added.reason = proposed.reason;
    added.origin = origin;
    added.infeasible = proposed.classification == "infeasible";
    goal_ids[proposed.id] = added.id;
    goals_.push_back(std::move(added));
  }
  std::map<std::string, std::string> step_ids;
  for (const ProposedStep& proposed : plan.steps) step_ids[proposed.id] = "t" + std::to_string(next_step_++);
  std::vector<std::string> added_ids;
  for (const ProposedStep& proposed : plan.steps) {
    Step step;
    step.id = step_ids[proposed.id];
    step.kind = proposed.kind;
    step.assignees = proposed.assignees;
    step.task = proposed.task;
    for (const std::string& dependency : proposed.depends_on) {
      auto renamed = step_ids.find(dependency);
      step.depends_on.push_back(renamed != step_ids.end() ? renamed->second : dependency);
    }
    auto goal_id = goal_ids.find(proposed.goal);
    step.goal = goal_id != goal_ids.end() ? goal_id->second : proposed.goal;
    if (!proposed.resumes.empty()) {
      auto resumed = goal_ids.find(proposed.resumes);
      step.resumes = resumed != goal_ids.end() ? resumed->second : proposed.resumes;
    }
    if (step.assignees.size() > 1) step.team_id = "team-" + step.id;
    for (const std::string& member : step.assignees) step.member_states[member] = TASK_PENDING;
    added_ids.push_back(step.id);
    steps_.push_back(std::move(step));
  }
  for (const ProposedGoal& proposed : plan.goals) {
    Goal* named = find_goal(goal_ids[proposed.id]);
    const bool given_steps = std::any_of(plan.steps.begin(), plan.steps.end(), [&](const ProposedStep& s) {
      return s.goal == proposed.id || s.resumes == proposed.id;
    });
    if (named != nullptr) named->holds = !given_steps && named->classification != "infeasible";
  }
  for (Goal& g : goals_) {
    std::set<std::string> assignees(g.assignees.begin(), g.assignees.end());
    for (const Step* step : steps_of(g.id)) {
      if (step->kind != STEP_STOP) assignees.insert(step->assignees.begin(), step->assignees.end());
    }
    g.assignees.assign(assignees.begin(), assignees.end());
  }
  return added_ids;
}

std::vector<std::string> Mission::ready_steps() const {
  std::vector<std::string> ready;
  std::set<std::string> claimed;  // robots given a step in this round
  for (const Step& step : steps_) {
    if (step.dispatched || step.state != TASK_PENDING) continue;
    const bool dependencies_done = std::all_of(step.depends_on.begin(), step.depends_on.end(), [&](const std::string& id) {
      const Step* dependency = this->step(id);
      return dependency == nullptr || dependency->state == TASK_COMPLETED;
    });
    if (!dependencies_done) continue;
    if (step.kind == STEP_TASK) {
      const bool free = std::none_of(step.assignees.begin(), step.assignees.end(), [&](const std::string& robot) {
        return robot_busy(robot) || claimed.count(robot) > 0;
      });
      if (!free) continue;
      claimed.insert(step.assignees.begin(), step.assignees.end());
    }
    ready.push_back(step.id);
  }
  return ready;
}

void Mission::mark_dispatched(const std::string& step_id) {
  if (Step* step = find_step(step_id)) {
    step->dispatched = true;
    if (step->kind == STEP_HUMAN && step->state == TASK_PENDING) step->state = TASK_IN_PROGRESS;  // waiting for the person
  }
}

bool Mission::robot_busy(const std::string& robot) const { return running_step(robot).has_value(); }

std::optional<std::string> Mission::running_step(const std::string& robot) const {
  for (const Step& step : steps_) {
    if (step.kind != STEP_TASK || !step.dispatched || is_terminal(step.state)) continue;
    auto member = step.member_states.find(robot);
    if (member != step.member_states.end() && !is_terminal(member->second)) return step.id;
  }
  return std::nullopt;
}

bool Mission::accepts_status(const std::string& step_id, const std::string& robot, TaskState state) const {
  const Step* s = step(step_id);
  if (s == nullptr || !s->dispatched || s->kind == STEP_HUMAN || s->state == TASK_CANCELLED) return false;
  auto member = s->member_states.find(robot);
  if (member == s->member_states.end() || is_terminal(member->second)) return false;
  return member->second != state;
}

std::vector<std::string> Mission::unfinished_steps_of(const std::string& robot) const {
  std::vector<std::string> out;
  for (const Step& s : steps_) {
    if (is_terminal(s.state) || s.kind == STEP_STOP) continue;
    auto member = s.member_states.find(robot);
    if (member != s.member_states.end() && !is_terminal(member->second)) out.push_back(s.id);
  }
  return out;
}

bool Mission::on_status(const std::string& step_id, const std::string& robot, TaskState state,
                        const std::string& detail) {
  Step* step = find_step(step_id);
  if (step == nullptr || !step->dispatched || step->kind == STEP_HUMAN) return false;
  auto member = step->member_states.find(robot);
  if (member == step->member_states.end()) return false;  // not an assignee: never trusted
  if (is_terminal(member->second)) return false;         // a finished member does not come back
  member->second = state;
  if (!detail.empty()) step->detail = detail;
  // The step's state follows its members: any failure fails it, all done completes it.
  bool all_completed = true;
  bool any_failed = false;
  bool any_interrupted = false;
  bool any_running = false;
  for (const auto& [name, member_state] : step->member_states) {
    all_completed = all_completed && member_state == TASK_COMPLETED;
    any_failed = any_failed || member_state == TASK_FAILED;
    any_interrupted = any_interrupted || member_state == TASK_INTERRUPTED || member_state == TASK_CANCELLED;
    any_running = any_running || member_state == TASK_IN_PROGRESS;
  }
  const TaskState before = step->state;
  if (any_failed) step->state = TASK_FAILED;
  else if (all_completed) step->state = TASK_COMPLETED;
  else if (any_interrupted) step->state = TASK_INTERRUPTED;
  else if (any_running) step->state = TASK_IN_PROGRESS;
  if (step->state != before && is_terminal(step->state)) on_step_finished(*step);
  return true;
}

bool Mission::on_human_done(const std::string& step_id) {
  Step* step = find_step(step_id);
  if (step == nullptr || step->kind != STEP_HUMAN || is_terminal(step->state)) return false;
  step->state = TASK_COMPLETED;
  step->detail = "reported done by a human";
  on_step_finished(*step);
  return true;
}

std::vector<std::string> Mission::open_human_steps(const std::string& goal_id) const {
  std::vector<std::string> open;
  for (const Step* step : steps_of(goal_id)) {
    if (step->kind == STEP_HUMAN && !is_terminal(step->state)) open.push_back(step->id);
  }
  return open;
}

bool Mission::only_humans_work_on(const std::string& goal_id) const {
  bool any_human = false;
  for (const Step* step : steps_of(goal_id)) {
    if (is_terminal(step->state)) continue;
    if (step->kind != STEP_HUMAN) return false;
    any_human = true;
  }
  return any_human;
}

std::vector<std::string> Mission::release_human_steps(const std::string& goal_id, const std::string& detail) {
  std::vector<std::string> released;
  for (Step& step : steps_) {
    if (step.goal != goal_id || step.kind != STEP_HUMAN || is_terminal(step.state)) continue;
    step.state = TASK_FAILED;
    step.detail = detail;
    released.push_back(step.id);
  }
  return released;
}

void Mission::on_step_finished(Step& finished) {
  if (finished.state != TASK_COMPLETED || finished.resumes.empty()) return;
  // Work that was interrupted is done once the step that resumed it is done.
  for (Step& step : steps_) {
    if (step.goal == finished.resumes && step.state == TASK_INTERRUPTED) {
      step.state = TASK_COMPLETED;
      step.detail = "interrupted, then resumed and completed by " + finished.id;
    }
  }
}

TaskState Mission::goal_state(const std::string& goal_id) const {
  const Goal* g = goal(goal_id);
  if (g == nullptr || g->cancelled) return TASK_CANCELLED;
  if (g->infeasible) return TASK_FAILED;
  const auto steps = steps_of(goal_id);
  bool all_completed = true;
  bool any_running = false;
  bool any_interrupted = false;
  bool any_live = false;
  for (const Step* step : steps) {
    if (step->state == TASK_FAILED) return TASK_FAILED;
    all_completed = all_completed && step->state == TASK_COMPLETED;
    // A stop is not progress on the goal; dispatched work not yet reported is.
    any_running = any_running || (step->kind != STEP_STOP && (step->state == TASK_IN_PROGRESS ||
                                                              (step->dispatched && step->state == TASK_PENDING)));
    any_interrupted = any_interrupted || step->state == TASK_INTERRUPTED;
    any_live = any_live || !is_terminal(step->state);
  }
  // Replanned as infeasible (its robot away): the steps it finished before do not finish it.
  if (!any_live && g->classification == "infeasible") return TASK_PENDING;
  if (!any_live && g->holds) return TASK_COMPLETED;
  if (steps.empty()) return TASK_PENDING;
  if (all_completed) return TASK_COMPLETED;
  if (any_running) return TASK_IN_PROGRESS;
  if (any_interrupted) return TASK_INTERRUPTED;
  return TASK_PENDING;
}

bool Mission::all_goals_finished() const {
  return std::all_of(goals_.begin(), goals_.end(), [&](const Goal& g) {
    const TaskState state = goal_state(g.id);
    return state == TASK_COMPLETED || state == TASK_FAILED || state == TASK_CANCELLED;
  });
}

const Step* Mission::step(const std::string& id) const {
  for (const Step& s : steps_) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

Step* Mission::find_step(const std::string& id) { return const_cast<Step*>(static_cast<const Mission*>(this)->step(id)); }

Goal* Mission::find_goal(const std::string& id) { return const_cast<Goal*>(static_cast<const Mission*>(this)->goal(id)); }

const Goal* Mission::goal(const std::string& id) const {
  for (const Goal& g : goals_) {
    if (g.id == id) return &g;
  }
  return nullptr;
}

std::vector<const Step*> Mission::steps_of(const std::string& goal_id) const {
  std::vector<const Step*> out;
  for (const Step& s : steps_) {
    if (s.goal == goal_id && s.state != TASK_CANCELLED) out.push_back(&s);
  }
  return out;
}

bool Mission::retirable(const Goal& goal) const {
  const TaskState state = goal_state(goal.id);
  if (state != TASK_COMPLETED && state != TASK_CANCELLED && !goal.infeasible) return false;
  return std::all_of(steps_.begin(), steps_.end(), [&](const Step& step) {
    return step.goal != goal.id || is_terminal(step.state);
  });
}

Mission::Retired Mission::retire_finished(std::size_t keep, const std::set<std::string>& kept) {
  Retired retired;
  std::set<std::string> leaving;
  std::size_t finished = 0;
  for (auto goal = goals_.rbegin(); goal != goals_.rend(); ++goal) {  // the newest `keep` stay
    if (kept.count(goal->id) == 0 && retirable(*goal) && ++finished > keep) leaving.insert(goal->id);
  }
  if (leaving.empty()) return retired;
  // A live step that waits on a leaving step or resumes a leaving goal keeps it.
  for (const Step& step : steps_) {
    if (is_terminal(step.state) || leaving.count(step.goal) > 0) continue;
    leaving.erase(step.resumes);
    for (const std::string& dependency : step.depends_on) {
      if (const Step* needed = this->step(dependency)) leaving.erase(needed->goal);
    }
  }
  if (leaving.empty()) return retired;
  std::erase_if(steps_, [&](const Step& step) {
    if (leaving.count(step.goal) == 0) return false;
    retired.steps.push_back(step.id);
    return true;
  });
  std::erase_if(goals_, [&](const Goal& goal) {
    if (leaving.count(goal.id) == 0) return false;
    retired.goals.push_back(goal.id);
    return true;
  });
  retired_goals_ += retired.goals.size();
  return retired;
}

Plan Mission::snapshot(const std::string& plan_id, uint32_t revision, const std::string& trigger,
                       const std::string& message) const {
  Plan plan;
  plan.plan_id(plan_id);
  plan.revision(revision);
  plan.trigger(trigger);
  plan.message(message);
  plan.retired_goals(static_cast<uint32_t>(retired_goals_));
  for (const Goal& g : goals_) {
    PlanGoal out;
    out.id(g.id);
    out.text(g.text);
    out.classification(g.classification);
    out.reason(g.reason);
    out.origin(g.origin);
    out.assignees(g.assignees);
    out.state(goal_state(g.id));
    std::vector<std::string> ids;
    for (const Step* s : steps_of(g.id)) ids.push_back(s->id);
    out.steps(ids);
    plan.goals().push_back(out);
  }
  for (const Step& s : steps_) {
    PlanStep out;
    out.id(s.id);
    out.kind(s.kind);
    out.assignees(s.assignees);
    out.task(s.task);
    out.depends_on(s.depends_on);
    out.resumes(s.resumes);
    out.goal(s.goal);
    out.team_id(s.team_id);
    out.state(s.state);
    out.detail(s.detail);
    plan.steps().push_back(out);
  }
  return plan;
}

}  // namespace comuros::task_manager
