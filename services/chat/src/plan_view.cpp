#include "comuros/chat/plan_view.h"

#include "comuros/dds/names.h"

namespace comuros::chat {

using nlohmann::json;

bool is_terminal(TaskState state) {
  return state == TASK_COMPLETED || state == TASK_FAILED || state == TASK_CANCELLED;
}

json plan_json(const Plan& plan) {
  json out = {{"plan_id", plan.plan_id()}, {"revision", plan.revision()}, {"stamp", plan.stamp()},
              {"trigger", plan.trigger()}, {"message", plan.message()},   {"retired_goals", plan.retired_goals()},
              {"goals", json::array()}, {"steps", json::array()}};
  for (const PlanGoal& goal : plan.goals()) {
    out["goals"].push_back({{"id", goal.id()},
                            {"text", goal.text()},
                            {"classification", goal.classification()},
                            {"reason", goal.reason()},
                            {"steps", goal.steps()},
                            {"state", to_string(goal.state())},
                            {"origin", goal.origin()},
                            {"assignees", goal.assignees()}});
  }
  for (const PlanStep& step : plan.steps()) {
    out["steps"].push_back({{"id", step.id()},
                            {"kind", to_string(step.kind())},
                            {"assignees", step.assignees()},
                            {"task", step.task()},
                            {"depends_on", step.depends_on()},
                            {"resumes", step.resumes()},
                            {"goal", step.goal()},
                            {"team_id", step.team_id()},
                            {"state", to_string(step.state())},
                            {"detail", step.detail()}});
  }
  return out;
}

}  // namespace comuros::chat
