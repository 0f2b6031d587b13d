// The planning prompt in the paper's two parts: static rules (task classes,
// allocation policy, replanning procedure, output format) and the dynamic
// context (command, robots with capabilities, morphology and live state,
// goal and step statuses, recent chat, events). The same context goes along
// as structured JSON for the builtin model.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace comuros::task_manager {

struct ChatTurn {
  std::string role;
  std::string source;
  std::string text;
};

struct PlanningInput {
  std::string command;                      // "" for event-only replanning
  nlohmann::json events = nlohmann::json::array();
  nlohmann::json robots;
  nlohmann::json objects;
  nlohmann::json places;
  nlohmann::json goals = nlohmann::json::array();
  nlohmann::json steps = nlohmann::json::array();
  std::vector<ChatTurn> history;            // recent turns, already bounded by the caller (history.h)
  std::string history_summary;              // what is older than `history`, summarised ("" = nothing)
  std::vector<std::string> scenario_rules;  // task-specific and replanning rules of the scenario
  std::vector<std::string> previous_problems;  // set when asking again after a rejected plan
  // The scenario's known intents: [{phrases, means, cancels_latest}].
  nlohmann::json intents = nlohmann::json::array();
  bool humans = false;                      // a person ("human") may take steps no robot can do
  nlohmann::json teams = nlohmann::json::array();  // formation teams (scenario::teams_json)
};

// What the prompts list of the mission: every unfinished goal and the 10 most
// recent finished (COMPLETED/CANCELLED) ones, with their steps; `omitted`
// older finished goals are only counted, so the prompt does not grow with the
// mission. (The builtin model's context_json keeps everything.)
struct RecentGoals {
  nlohmann::json goals = nlohmann::json::array();
  nlohmann::json steps = nlohmann::json::array();
  size_t omitted = 0;
};
RecentGoals recent_goals(const PlanningInput& input);

nlohmann::json planning_context(const PlanningInput& input);
nlohmann::json planning_messages(const PlanningInput& input);

}  // namespace comuros::task_manager
