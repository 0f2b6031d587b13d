#include "comuros/task_manager/plan_verifier.h"

#include <map>
#include <set>

#include "comuros/planning/plan_check.h"
#include "comuros/planning/world.h"
#include "comuros/text.h"

namespace comuros::task_manager {

using nlohmann::json;

namespace {

std::string normalized_task(const std::string& task) {
  std::string out;
  for (const std::string& word : text::split(text::lower(task), ' ')) {
    std::string w = text::trim(word);
    while (!w.empty() && (w.back() == '.' || w.back() == ',')) w.pop_back();
    if (w.empty() || w == "the" || w == "a" || w == "an" || w == "please") continue;
    out += (out.empty() ? "" : " ") + w;
  }
  return out;
}

std::string describe(const ProposedStep& step) {
  return "step " + step.id + " (" + text::join(step.assignees, " + ") + ": " +
         (step.kind == STEP_STOP ? std::string("STOP") : step.task) + ")";
}

}  // namespace

bool asks_to_repeat(const std::string& command) {
  const std::string t = " " + text::lower(command) + " ";
  for (const char* word : {" again", "repeat", " redo", "once more", "one more time"}) {
    if (t.find(word) != std::string::npos) return true;
  }
  return false;
}

Verification verify_plan(const ProposedPlan& plan, const json& context, const std::string& command) {
  Verification out;
  std::map<std::string, std::string> goal_status;
  std::map<std::string, std::string> goal_request;  // goal id -> its normalized text
  for (const json& goal : context.value("goals", json::array())) {
    goal_status[goal.value("id", std::string())] = goal.value("status", std::string());
    goal_request[goal.value("id", std::string())] = normalized_task(goal.value("text", std::string()));
  }
  // Completed work: steps COMPLETED within goals that are COMPLETED.
  struct CompletedStep {
    std::string id;
    std::string request;  // its goal's normalized text
  };
  std::multimap<std::string, CompletedStep> completed_tasks;  // normalized task -> steps
  for (const json& step : context.value("steps", json::array())) {
    if (step.value("status", std::string()) != "COMPLETED" || step.value("kind", std::string("task")) != "task") continue;
    auto goal = goal_status.find(step.value("goal", std::string()));
    if (goal == goal_status.end() || goal->second != "COMPLETED") continue;
    completed_tasks.emplace(normalized_task(step.value("task", std::string())),
                            CompletedStep{step.value("id", std::string()), goal_request[goal->first]});
  }
  std::set<std::string> unavailable;
  for (const json& robot : context.value("robots", json::array())) {
    const json state = robot.value("state", json::object());
    if (state.is_object() && state.contains("available") && state["available"].is_boolean() &&
        !state["available"].get<bool>()) {
      unavailable.insert(robot.value("name", std::string()));
    }
  }
  const bool repeat = asks_to_repeat(command);

  std::set<std::string> infeasible;
  for (const ProposedGoal& goal : plan.goals) {
    if (goal.classification == "infeasible") infeasible.insert(goal.id);
    auto status = goal_status.find(goal.id);
    if (status != goal_status.end() && status->second == "COMPLETED" && !repeat) {
      out.errors.push_back("goal " + goal.id + " is already COMPLETED; do not plan it again (the user did not ask to repeat it)");
    }
  }
  for (const ProposedStep& step : plan.steps) {
    const std::string what = describe(step);
    if (step.kind == STEP_TASK && step.assignees.size() > 1) {
      std::set<std::string> members(step.assignees.begin(), step.assignees.end());
      if (members.size() != step.assignees.size()) out.errors.push_back(what + " names a team member twice");
      if (members.count("human") > 0) {
        out.errors.push_back(what + ": a team step has robots only; give the human a step of its own (kind human)");
      }
    }
    if (step.kind == STEP_HUMAN && (step.assignees.size() != 1 || step.assignees.front() != "human")) {
      out.errors.push_back(what + ": a human step has exactly one assignee, 'human'");
    }
    for (const std::string& robot : step.assignees) {
      if (unavailable.count(robot) > 0 && step.kind != STEP_STOP) {
        out.errors.push_back(what + ": " + robot + " is not available (lost or offline); use another robot");
      }
    }
    if (infeasible.count(step.goal) > 0) out.errors.push_back(what + " serves goal " + step.goal + ", which is infeasible");
    auto status = goal_status.find(step.goal);
    if (status != goal_status.end() && status->second == "COMPLETED" && !repeat) {
      out.errors.push_back(what + " serves goal " + step.goal + ", which is already COMPLETED (completed work is never redone unless asked)");
    }
    auto resumed = goal_status.find(step.resumes);
    if (!step.resumes.empty() && resumed != goal_status.end() && resumed->second == "COMPLETED") {
      out.errors.push_back(what + " resumes goal " + step.resumes + ", which is already COMPLETED");
    }
    // A step of a goal the user just asked for is what the user wants; elsewhere it must not redo work.
    const bool for_new_goal = !command.empty() && !step.goal.empty() && goal_status.count(step.goal) == 0;
    if (step.kind == STEP_TASK && !repeat && !for_new_goal) {
      // A goal the user asked for again (same text as a finished one: the soak's
      // alternating rounds, "carry it to (4, 0)" every other time) may redo that
      // goal's steps when it is replanned, as it could when it was planned.
      const bool unfinished_goal = status != goal_status.end() && status->second != "COMPLETED";
      const auto [first, last] = completed_tasks.equal_range(normalized_task(step.task));
      for (auto done = first; done != last; ++done) {
        if (unfinished_goal && done->second.request == goal_request[step.goal]) continue;
        out.errors.push_back(what + " redoes completed step " + done->second.id +
                             " (the user did not ask to repeat it; leave completed work alone)");
        break;
      }
    }
  }

  auto world = planning::load_world(context, false);
  if (!world) {
    out.warnings.push_back("the plan could not be simulated: " + world.error().message);
    return out;
  }
  std::vector<planning::CheckStep> steps;
  for (const ProposedStep& step : plan.steps) {
    steps.push_back({step.id, step.kind == STEP_STOP ? "stop" : step.kind == STEP_HUMAN ? "human" : "task",
                     step.assignees, step.task, step.depends_on});
  }
  std::map<std::string, const ProposedStep*> by_id;
  for (const ProposedStep& step : plan.steps) by_id[step.id] = &step;
  for (const planning::StepCheck& check : planning::simulate_steps(std::move(*world), steps)) {
    if (check.outcome == planning::StepCheck::Outcome::kOk) continue;
    const std::string what = describe(*by_id[check.step]);
    for (const std::string& problem : check.problems) {
      if (check.outcome == planning::StepCheck::Outcome::kFailed) out.errors.push_back(what + ": " + problem);
      else out.warnings.push_back(what + " cannot be checked: " + problem);
    }
  }
  return out;
}

}  // namespace comuros::task_manager
