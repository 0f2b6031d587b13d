#include "comuros/task_manager/planning_input.h"

namespace comuros::task_manager {

using nlohmann::json;

json goals_json(const Mission& mission, const std::set<std::string>& given_up) {
  json goals = json::array();
  for (const Goal& goal : mission.goals()) {
    goals.push_back({{"id", goal.id}, {"text", goal.text}, {"assignees", goal.assignees},
                     {"classification", goal.classification}, {"status", to_string(mission.goal_state(goal.id))}});
    if (given_up.count(goal.id) > 0) goals.back()["given_up"] = true;
  }
  return goals;
}

json steps_json(const Mission& mission) {
  json steps = json::array();
  for (const Step& step : mission.steps()) {
    if (step.state == TASK_CANCELLED) continue;
    steps.push_back({{"id", step.id}, {"goal", step.goal}, {"kind", to_string(step.kind)}, {"assignees", step.assignees},
                     {"task", step.task}, {"status", to_string(step.state)}});
  }
  return steps;
}

PlanningInput make_planning_input(const scenario::Scenario& scenario, const Belief& belief, const Mission& mission,
                                  const ChatHistory* history, const std::string& command, const json& events,
                                  const std::set<std::string>& given_up) {
  PlanningInput input;
  input.command = command;
  input.events = events;
  input.robots = belief.robots_json([&](const std::string& robot) { return mission.running_step(robot).value_or(""); });
  input.objects = belief.objects_json();
  input.places = scenario::places_json(scenario);
  input.goals = goals_json(mission, given_up);
  input.steps = steps_json(mission);
  input.scenario_rules = scenario.task_specific_rules;
  input.scenario_rules.insert(input.scenario_rules.end(), scenario.task_replanning_rules.begin(),
                              scenario.task_replanning_rules.end());
  for (const scenario::IntentSpec& intent : scenario.intents) {
    input.intents.push_back({{"phrases", intent.phrases}, {"means", intent.means}, {"cancels_latest", intent.cancels_latest}});
  }
  input.humans = scenario.humans;
  input.teams = scenario::teams_json(scenario);
  if (history != nullptr) {
    input.history = history->recent();
    input.history_summary = history->summary();
  }
  return input;
}

Planner::MissionView mission_view(const Mission& mission) {
  Planner::MissionView view;
  for (const Goal& goal : mission.goals()) {
    const TaskState state = mission.goal_state(goal.id);
    if (state == TASK_COMPLETED || state == TASK_CANCELLED) continue;
    // A goal found infeasible is still one of the mission's (the context
    // shows it unfinished): a replan once its robot is back gives it steps,
    // which may "resume" it. There is nothing of it to resume by default.
    view.existing_goals.insert(goal.id);
    if (goal.assignees.size() == 1 && !goal.infeasible) view.resumable[goal.assignees.front()] = goal.id;
  }
  for (const Step& step : mission.steps()) view.existing_steps.insert(step.id);
  return view;
}

}  // namespace comuros::task_manager
