#include "comuros/task_manager/plan_reader.h"

#include <functional>
#include <map>

#include "comuros/text.h"

namespace comuros::task_manager {

using nlohmann::json;

namespace {

std::string strip_fences(const std::string& text) {
  const size_t open = text.find('{');
  const size_t close = text.rfind('}');
  if (open == std::string::npos || close == std::string::npos || close < open) return text;
  return text.substr(open, close - open + 1);
}

std::vector<std::string> string_list(const json& node, const std::string& where, std::vector<std::string>& problems) {
  std::vector<std::string> out;
  if (node.is_null()) return out;
  if (!node.is_array()) {
    problems.push_back(where + " must be a list of strings");
    return out;
  }
  for (const json& item : node) {
    if (item.is_string()) out.push_back(item.get<std::string>());
    else problems.push_back(where + " must contain only strings");
  }
  return out;
}

std::string text_field(const json& node, const char* key) {
  return node.contains(key) && node[key].is_string() ? node[key].get<std::string>() : "";
}

}  // namespace

ReadPlan read_plan(const std::string& model_output, const PlanCheckInput& input) {
  ReadPlan out;
  auto& problems = out.problems;
  json root;
  try {
    root = json::parse(strip_fences(model_output));
  } catch (const json::exception& error) {
    problems.push_back(std::string("the plan is not valid JSON: ") + error.what());
    return out;
  }
  if (!root.is_object()) {
    problems.push_back("the plan must be a JSON object with goals, steps and message");
    return out;
  }
  out.plan.message = text_field(root, "message");
  const json goals = root.value("goals", json::array());
  const json steps = root.value("steps", json::array());
  if (!goals.is_array() || !steps.is_array()) {
    problems.push_back("goals and steps must be lists");
    return out;
  }
  std::set<std::string> goal_ids = input.existing_goals;
  std::set<std::string> new_goal_ids;
  for (size_t i = 0; i < goals.size(); ++i) {
    const std::string where = "goals[" + std::to_string(i) + "]";
    if (!goals[i].is_object()) {  // value() below would throw on a string or a list
      problems.push_back(where + " must be an object with id, text, classification and steps");
      continue;
    }
    ProposedGoal goal;
    goal.id = text_field(goals[i], "id");
    goal.text = text_field(goals[i], "text");
    goal.classification = text_field(goals[i], "classification");
    goal.reason = text_field(goals[i], "reason");
    goal.steps = string_list(goals[i].value("steps", json::array()), where + ".steps", problems);
    if (goal.id.empty()) problems.push_back(where + ".id is missing");
    if (!new_goal_ids.insert(goal.id).second) problems.push_back(where + ".id '" + goal.id + "' appears twice");
    static const std::set<std::string> classes{"independent", "sequential", "coordinated", "infeasible"};
    if (classes.count(goal.classification) == 0) {
      problems.push_back(where + ".classification '" + goal.classification +
                         "' must be independent, sequential, coordinated or infeasible");
    }
    if (goal.classification == "infeasible" && goal.reason.empty()) {
      problems.push_back(where + " is infeasible but gives no reason for the user");
    }
    if (goal.classification != "infeasible" && goal.text.empty()) problems.push_back(where + ".text is missing");
    goal_ids.insert(goal.id);
    out.plan.goals.push_back(std::move(goal));
  }
  std::map<std::string, size_t> step_index;
  for (size_t i = 0; i < steps.size(); ++i) {
    const std::string where = "steps[" + std::to_string(i) + "]";
    if (!steps[i].is_object()) {
      problems.push_back(where + " must be an object with id, kind, assignees, task and goal");
      continue;
    }
    ProposedStep step;
    step.id = text_field(steps[i], "id");
    const std::string kind = text_field(steps[i], "kind");
    step.task = text_field(steps[i], "task");
    step.goal = text_field(steps[i], "goal");
    step.resumes = text_field(steps[i], "resumes");
    step.assignees = string_list(steps[i].value("assignees", json::array()), where + ".assignees", problems);
    step.depends_on = string_list(steps[i].value("depends_on", json::array()), where + ".depends_on", problems);
    if (step.id.empty()) problems.push_back(where + ".id is missing");
    if (step_index.count(step.id) > 0 || input.existing_steps.count(step.id) > 0) {
      problems.push_back(where + ".id '" + step.id + "' is not unique");
    }
    step_index[step.id] = out.plan.steps.size();  // its place in out.plan.steps (skipped entries leave none)
    if (kind == "task" || kind.empty()) step.kind = STEP_TASK;
    else if (kind == "stop") step.kind = STEP_STOP;
    else if (kind == "human") step.kind = STEP_HUMAN;
    else problems.push_back(where + ".kind '" + kind + "' must be task, stop or human");
    if (step.assignees.empty()) problems.push_back(where + " has no assignees");
    for (const std::string& assignee : step.assignees) {
      if (step.kind == STEP_HUMAN) {
        if (assignee != "human") problems.push_back(where + " is a human step; its assignee must be 'human'");
      } else if (input.robots.count(assignee) == 0) {
        problems.push_back(where + ".assignees: '" + assignee + "' is not a robot of this scenario (exact names only: " +
                           text::join(std::vector<std::string>(input.robots.begin(), input.robots.end()), ", ") + ")");
      }
    }
    if (step.kind == STEP_STOP && step.assignees.size() != 1) problems.push_back(where + ": a stop step names one robot");
    if (step.kind != STEP_STOP && step.task.empty()) problems.push_back(where + ".task is missing");
    if (!step.goal.empty() && goal_ids.count(step.goal) == 0) {
      problems.push_back(where + ".goal '" + step.goal + "' is not a goal of this plan or of the mission");
    }
    if (!step.resumes.empty() && input.existing_goals.count(step.resumes) == 0) {
      problems.push_back(where + ".resumes '" + step.resumes + "' is not an unfinished goal of the mission");
    }
    out.plan.steps.push_back(std::move(step));
  }
  for (const ProposedStep& step : out.plan.steps) {
    for (const std::string& dependency : step.depends_on) {
      if (step_index.count(dependency) == 0 && input.existing_steps.count(dependency) == 0) {
        problems.push_back("step " + step.id + " depends on unknown step '" + dependency + "'");
      }
    }
  }
  // Dependencies must form a DAG (colouring DFS over the plan's own steps).
  std::map<std::string, int> colour;
  std::function<bool(const std::string&)> cyclic = [&](const std::string& id) {
    if (step_index.count(id) == 0) return false;
    if (colour[id] == 1) return true;
    if (colour[id] == 2) return false;
    colour[id] = 1;
    for (const std::string& dependency : out.plan.steps[step_index[id]].depends_on) {
      if (cyclic(dependency)) return true;
    }
    colour[id] = 2;
    return false;
  };
  for (const ProposedStep& step : out.plan.steps) {
    if (colour[step.id] == 0 && cyclic(step.id)) {
      problems.push_back("the dependencies form a cycle through step " + step.id);
      break;
    }
  }
  out.plan.cancel_goals = string_list(root.value("cancel_goals", json::array()), "cancel_goals", problems);
  for (const std::string& id : out.plan.cancel_goals) {
    if (input.existing_goals.count(id) == 0) problems.push_back("cancel_goals: '" + id + "' is not an unfinished goal of the mission");
  }
  for (const ProposedGoal& goal : out.plan.goals) {
    for (const std::string& id : goal.steps) {
      if (step_index.count(id) == 0) problems.push_back("goal " + goal.id + " lists unknown step '" + id + "'");
    }
  }
  return out;
}

const json& plan_schema() {
  static const json schema = json::parse(R"({
    "type": "object",
    "additionalProperties": false,
    "required": ["goals", "steps", "cancel_goals", "message"],
    "properties": {
      "goals": {"type": "array", "items": {
        "type": "object", "additionalProperties": false,
        "required": ["id", "text", "classification", "reason", "steps"],
        "properties": {
          "id": {"type": "string"}, "text": {"type": "string"},
          "classification": {"type": "string", "enum": ["independent", "sequential", "coordinated", "infeasible"]},
          "reason": {"type": "string"},
          "steps": {"type": "array", "items": {"type": "string"}}}}},
      "steps": {"type": "array", "items": {
        "type": "object", "additionalProperties": false,
        "required": ["id", "kind", "assignees", "task", "depends_on", "resumes", "goal"],
        "properties": {
          "id": {"type": "string"},
          "kind": {"type": "string", "enum": ["task", "stop", "human"]},
          "assignees": {"type": "array", "items": {"type": "string"}},
          "task": {"type": "string"},
          "depends_on": {"type": "array", "items": {"type": "string"}},
          "resumes": {"type": "string"},
          "goal": {"type": "string"}}}},
      "cancel_goals": {"type": "array", "items": {"type": "string"}},
      "message": {"type": "string"}
    }
  })");
  return schema;
}

}  // namespace comuros::task_manager
