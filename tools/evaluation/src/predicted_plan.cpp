#include "comuros/evaluation/predicted_plan.h"

#include <map>
#include <set>

#include "comuros/dds/names.h"
#include "comuros/planning/plan_check.h"
#include "comuros/planning/world.h"

namespace comuros::evaluation {

using nlohmann::json;

PredictedPlan predicted_plan(const task_manager::SessionRound& session_round) {
  const task_manager::PlanningRound& round = session_round.round;
  PredictedPlan out;
  out.valid = round.valid();
  out.problems = round.problems;
  if (!round.failure.empty()) out.problems.insert(out.problems.begin(), round.failure);
  for (const task_manager::ProposedGoal& goal : round.plan.goals) out.classes.push_back(goal.classification);
  std::vector<planning::CheckStep> checks;
  for (const task_manager::ProposedStep& s : round.plan.steps) {
    PredictedStep step;
    step.id = s.id;
    step.kind = s.kind == STEP_STOP ? "stop" : s.kind == STEP_HUMAN ? "human" : "task";
    step.assignees = s.assignees;
    step.task = s.kind == STEP_STOP ? std::string("STOP") : s.task;
    step.depends_on = s.depends_on;
    out.steps.push_back(step);
    checks.push_back({s.id, step.kind, s.assignees, s.task, s.depends_on});
  }
  // Availability and team rules are the verifier's too; a team step with a
  // human in it or a lost robot cannot be executed.
  std::set<std::string> unavailable;
  for (const json& robot : session_round.context.value("robots", json::array())) {
    const json state = robot.value("state", json::object());
    if (state.is_object() && state.value("available", true) == false) unavailable.insert(robot.value("name", std::string()));
  }
  std::map<std::string, PredictedStep*> by_id;
  for (PredictedStep& step : out.steps) {
    by_id[step.id] = &step;
    for (const std::string& robot : step.assignees) {
      if (step.kind != "stop" && unavailable.count(robot) > 0) step.infeasible = true;
      if (step.kind == "task" && step.assignees.size() > 1 && robot == "human") step.infeasible = true;
    }
  }
  auto world = planning::load_world(session_round.context, false);
  if (!world) return out;  // nothing can be checked: every step stays unchecked
  for (const planning::StepCheck& check : planning::simulate_steps(std::move(*world), checks)) {
    auto step = by_id.find(check.step);
    if (step == by_id.end()) continue;
    step->second->checked = check.outcome != planning::StepCheck::Outcome::kUnchecked;
    if (check.outcome == planning::StepCheck::Outcome::kFailed) step->second->infeasible = true;
  }
  return out;
}

}  // namespace comuros::evaluation
