#include "comuros/evaluation/ground_truth.h"

#include <algorithm>
#include <set>

#include "comuros/text.h"

namespace comuros::evaluation {

using nlohmann::json;

namespace {

Error invalid(const std::string& where, const std::string& what) { return make_error(ErrorCode::kInvalidArgument, where + ": " + what); }

const std::set<std::string>& known_classes() {
  static const std::set<std::string> classes{"independent", "sequential", "coordinated", "infeasible"};
  return classes;
}

Expected<std::vector<std::string>> strings(const json& node, const char* key, const std::string& where, bool required) {
  std::vector<std::string> out;
  if (!node.contains(key)) {
    if (required) return invalid(where + "." + key, "missing");
    return out;
  }
  if (!node[key].is_array()) return invalid(where + "." + key, "must be a list of strings");
  for (const json& item : node[key]) {
    if (!item.is_string() || item.get<std::string>().empty()) return invalid(where + "." + key, "must be a list of non-empty strings");
    out.push_back(item.get<std::string>());
  }
  return out;
}

Expected<TruthStep> read_step(const json& node, const std::string& where, const std::vector<std::string>& robots) {
  if (!node.is_object()) return invalid(where, "must be an object {id, kind, assignees, match, after, optional}");
  TruthStep step;
  step.id = node.value("id", std::string());
  if (step.id.empty()) return invalid(where + ".id", "missing (a short name other steps' 'after' can refer to)");
  step.kind = node.value("kind", std::string("task"));
  if (step.kind != "task" && step.kind != "stop" && step.kind != "human") return invalid(where + ".kind", "'" + step.kind + "': use task, stop or human");
  step.optional = node.value("optional", false);
  if (!node.contains("assignees") || !node["assignees"].is_array() || node["assignees"].empty()) {
    return invalid(where + ".assignees", "missing: a list of slots, each a robot name or a list of interchangeable robots");
  }
  for (const json& slot : node["assignees"]) {
    std::vector<std::string> names;
    if (slot.is_string()) names.push_back(slot.get<std::string>());
    else if (slot.is_array()) {
      for (const json& name : slot) {
        if (name.is_string()) names.push_back(name.get<std::string>());
      }
      if (names.size() != slot.size()) names.clear();
    }
    if (names.empty()) return invalid(where + ".assignees", "each slot is a robot name or a non-empty list of robot names");
    for (const std::string& name : names) {
      if (name != "human" && std::find(robots.begin(), robots.end(), name) == robots.end()) {
        return invalid(where + ".assignees", "'" + name + "' is not a robot of the scenario (robots: " + text::join(robots, ", ") + ", or human)");
      }
      if ((name == "human") != (step.kind == "human")) {
        return invalid(where + ".assignees", "a human step (kind human) has exactly the assignee 'human', and only a human step has it");
      }
    }
    step.slots.push_back(names);
  }
  auto groups = strings(node, "match", where, step.kind != "stop");
  if (!groups) return groups.error();
  for (const std::string& group : *groups) {
    std::vector<std::string> alternatives;
    for (const std::string& alternative : text::split(group, '|')) {
      const std::string a = text::trim(text::lower(alternative));
      if (!a.empty()) alternatives.push_back(a);
    }
    if (alternatives.empty()) return invalid(where + ".match", "'" + group + "' has no words");
    step.match.push_back(alternatives);
  }
  if (step.kind != "stop" && step.match.empty()) return invalid(where + ".match", "give at least one word group the step text must contain");
  auto after = strings(node, "after", where, false);
  if (!after) return after.error();
  step.after = *after;
  return step;
}

}  // namespace

bool TruthTask::infeasible() const { return classification.size() == 1 && classification.front() == "infeasible"; }

Expected<TruthTask> read_truth_task(const json& node, const std::string& where, const std::vector<std::string>& robots) {
  if (!node.is_object()) return invalid(where, "must be an object {id, command, classification, plans, why}");
  TruthTask task;
  task.id = node.value("id", std::string());
  if (task.id.empty()) return invalid(where + ".id", "missing");
  if (node.contains("command") && node["command"].is_string()) task.commands.push_back(node["command"].get<std::string>());
  auto phrasings = strings(node, "phrasings", where, false);
  if (!phrasings) return phrasings.error();
  task.commands.insert(task.commands.end(), phrasings->begin(), phrasings->end());
  auto setup = strings(node, "setup", where, false);
  if (!setup) return setup.error();
  task.setup = *setup;
  task.event = node.value("event", std::string());
  if (task.commands.empty() && task.event.empty()) {
    return invalid(where + ".command", "missing: the user's command (or 'phrasings', or 'setup' + 'event' for replanning)");
  }
  if (!task.event.empty() && task.setup.empty()) return invalid(where + ".setup", "missing: a replanning task needs the commands planned before its event");
  auto classes = strings(node, "classification", where, true);
  if (!classes) return classes.error();
  task.classification = *classes;
  for (const std::string& c : task.classification) {
    if (known_classes().count(c) == 0) return invalid(where + ".classification", "'" + c + "': use independent, sequential, coordinated or infeasible");
  }
  const bool infeasible = std::find(task.classification.begin(), task.classification.end(), "infeasible") != task.classification.end();
  if (infeasible && task.classification.size() > 1) return invalid(where + ".classification", "infeasible cannot be combined with other classes");
  task.why = node.value("why", std::string());
  if (task.why.empty()) return invalid(where + ".why", "missing: say how the ground truth was decided");
  const json plans = node.value("plans", json::array());
  if (!plans.is_array()) return invalid(where + ".plans", "must be a list of accepted plans");
  if (infeasible && !plans.empty()) return invalid(where + ".plans", "an infeasible task has no plans");
  if (!infeasible && plans.empty()) return invalid(where + ".plans", "missing: at least one accepted plan");
  for (size_t p = 0; p < plans.size(); ++p) {
    const std::string at = where + ".plans[" + std::to_string(p) + "]";
    TruthPlan plan;
    plan.name = plans[p].value("name", "plan " + std::to_string(p + 1));
    const json steps = plans[p].value("steps", json::array());
    if (!steps.is_array() || steps.empty()) return invalid(at + ".steps", "missing: the plan's steps");
    std::set<std::string> ids;
    for (size_t s = 0; s < steps.size(); ++s) {
      auto step = read_step(steps[s], at + ".steps[" + std::to_string(s) + "]", robots);
      if (!step) return step.error();
      if (!ids.insert(step->id).second) return invalid(at + ".steps[" + std::to_string(s) + "].id", "'" + step->id + "' appears twice");
      plan.steps.push_back(std::move(*step));
    }
    // 'after' may only name earlier steps: that also rules out cycles.
    std::set<std::string> earlier;
    for (size_t s = 0; s < plan.steps.size(); ++s) {
      for (const std::string& a : plan.steps[s].after) {
        if (earlier.count(a) == 0) {
          return invalid(at + ".steps[" + std::to_string(s) + "].after", "'" + a + "' is not an earlier step of this plan");
        }
      }
      earlier.insert(plan.steps[s].id);
    }
    task.plans.push_back(std::move(plan));
  }
  return task;
}

}  // namespace comuros::evaluation
