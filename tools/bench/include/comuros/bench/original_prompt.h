// The planning prompt as the original implementation built it, reconstructed
// from its published structure (../shared/reference/README.md and the paper,
// section III.A) for size comparisons: the static rules in the original's
// wording (our comuros-text profile), robots with capabilities, morphology and
// status, the time, task-specific rules, and the *whole* chat history,
// unbounded and included twice, as the original did. Not used to plan.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "comuros/task_manager/prompt.h"

namespace comuros::bench {

// `input.history` is ignored; `all_turns` is every turn of the mission so far.
nlohmann::json original_planning_messages(const task_manager::PlanningInput& input,
                                          const std::vector<task_manager::ChatTurn>& all_turns);

}  // namespace comuros::bench
