// Checks a plan (already read: exact names, ids, DAG) against the scenario
// and the mission before anything is dispatched:
//  - team steps name at least two distinct robots, human steps only "human",
//    no step goes to a robot that is not available (lost);
//  - infeasible goals have no steps; nothing serves or resumes a goal that is
//    COMPLETED, and no step repeats a COMPLETED step's task unless the command
//    asks to repeat ("again", "repeat", "redo", "once more") or the step's goal
//    asks for the same as the completed step's goal (a request made again);
//  - capability and morphology (payload, reach, posture such as "the dog must
//    be sitting to be loaded") by simulating the steps against the symbolic
//    model (comuros/planning/plan_check.h).
// Errors reject the plan; warnings (steps that cannot be checked, e.g.
// free-form texts) are shown with it.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "comuros/task_manager/mission.h"

namespace comuros::task_manager {

struct Verification {
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
  bool ok() const { return errors.empty(); }
};

// `context`: the planning context (planning_context()): robots with live state
// and primitives, objects, places, goals and steps with their status.
Verification verify_plan(const ProposedPlan& plan, const nlohmann::json& context, const std::string& command);

// Whether the user asks to do something again.
bool asks_to_repeat(const std::string& command);

}  // namespace comuros::task_manager
