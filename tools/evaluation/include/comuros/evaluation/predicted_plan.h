// What the pipeline produced for one scored round, in the metrics' terms:
// the plan's steps and goal classes, and per step whether the verifier's
// simulation against the symbolic model (the same one the task manager runs
// before dispatch) finds it infeasible or could not check it.
#pragma once

#include "comuros/evaluation/metrics.h"
#include "comuros/task_manager/planning_session.h"

namespace comuros::evaluation {

PredictedPlan predicted_plan(const task_manager::SessionRound& round);

}  // namespace comuros::evaluation
