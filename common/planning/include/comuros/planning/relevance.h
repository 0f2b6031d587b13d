// Backward relevance: the ground actions that can contribute to the goals.
// Why: a team of N robots grounds O(N^2) motions ("bot_7 go to bot_12"), but
// a command naming a few robots and targets needs only the actions that add a
// goal fact or (transitively) a precondition of such an action. With positive
// preconditions and goals, dropping the others from a plan leaves a valid plan,
// so searching over the relevant actions only loses no solution, and the
// relaxed-plan heuristic of every relevant fact is unchanged.
#pragma once

#include <vector>

#include "comuros/planning/grounding.h"

namespace comuros::planning {

// Ids of the relevant actions of `problem`, ascending.
std::vector<int> relevant_actions(const Problem& problem);

}  // namespace comuros::planning
