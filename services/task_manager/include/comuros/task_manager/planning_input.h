// What a planning round is given, built from the task manager's state: the
// belief (robots with live state, objects), the mission (goals and steps with
// status), the scenario's rules and the bounded chat history.
#pragma once

#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "comuros/scenario/scenario.h"
#include "comuros/task_manager/belief.h"
#include "comuros/task_manager/brain.h"
#include "comuros/task_manager/history.h"
#include "comuros/task_manager/mission.h"
#include "comuros/task_manager/prompt.h"

namespace comuros::task_manager {

// Goals in `given_up` are marked "given_up": planners leave them (Brain::given_up_goals).
nlohmann::json goals_json(const Mission& mission, const std::set<std::string>& given_up = {});
nlohmann::json steps_json(const Mission& mission);  // without cancelled steps

PlanningInput make_planning_input(const scenario::Scenario& scenario, const Belief& belief, const Mission& mission,
                                  const ChatHistory* history, const std::string& command, const nlohmann::json& events,
                                  const std::set<std::string>& given_up = {});

Planner::MissionView mission_view(const Mission& mission);

}  // namespace comuros::task_manager
