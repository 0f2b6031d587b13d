// Planning rounds of the task manager answered by the builtin planner, in
// process: what the scenario plan tests share.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "comuros/planning/builtin.h"
#include "comuros/scenario/scenario.h"
#include "comuros/task_manager/belief.h"
#include "comuros/task_manager/brain.h"
#include "comuros/task_manager/planning_input.h"

namespace comuros::task_manager::testing {

// The builtin planner as the model: answers from the request's context.
inline Expected<LlmReply> builtin(const LlmRequest& request) {
  LlmReply reply;
  auto plan = planning::builtin_plan(nlohmann::json::parse(request.context_json()));
  reply.ok(plan.has_value());
  if (plan) reply.content(plan->dump());
  else reply.error(plan.error().message);
  return reply;
}

struct Planned {
  PlanningRound round;
  std::vector<std::string> lines;  // "robot: task" in step order
};

// One planning round for `command` (may be "") and `events` over the belief and mission.
inline Planned plan_round(const scenario::Scenario& scenario, Belief& belief, Mission& mission,
                          const std::string& command, const nlohmann::json& events) {
  const Planner planner(scenario, BrainOptions{});
  PlanningInput input = make_planning_input(scenario, belief, mission, nullptr, command, events);
  Planned out{planner.run(input, mission_view(mission), builtin), {}};
  for (const ProposedStep& s : out.round.plan.steps) {
    out.lines.push_back((s.assignees.empty() ? std::string("?") : s.assignees.front()) + ": " +
                        (s.kind == STEP_STOP ? std::string("STOP") : s.task));
  }
  return out;
}

// The plan's message, its steps and its problems, for failure messages.
inline std::string dump(const Planned& p) {
  std::string out = p.round.plan.message + "\n";
  for (const auto& l : p.lines) out += "  " + l + "\n";
  for (const auto& e : p.round.problems) out += "  problem: " + e + "\n";
  return out;
}

// A scenario of the source tree's scenarios/ folder.
inline scenario::Scenario load_scenario(const std::string& spec) {
  auto loaded = scenario::load(std::string(COMUROS_SOURCE_DIR) + "/scenarios/" + spec);
  if (!loaded) throw std::runtime_error(loaded.error().message);
  return *loaded;
}

}  // namespace comuros::task_manager::testing
