// Planning rounds without robots, as `comuros plan` and `comuros bench
// planning` run them: a user command is planned from the scenario's initial
// state; when the plan is valid its steps count as started (stop steps as
// done), so that each later event is a replanning round against running work.
// One code path for both tools, so the benchmark scores exactly what a user
// of `comuros plan` would see.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <comuros_idl/Event.h>

#include "comuros/scenario/scenario.h"
#include "comuros/task_manager/belief.h"
#include "comuros/task_manager/brain.h"
#include "comuros/task_manager/mission.h"

namespace comuros::task_manager {

struct SessionRound {
  std::string command;          // "" for an event round
  nlohmann::json events = nlohmann::json::array();
  nlohmann::json context;       // the planning context the round was given (first attempt)
  PlanningRound round;
};

class PlanningSession {
 public:
  // `scenario` must outlive the session; `ask` is called once per attempt.
  PlanningSession(const scenario::Scenario& scenario, BrainOptions options, Planner::Ask ask);

  // One planning round for a user command. Returns whether the plan was valid
  // (then its steps count as started).
  bool say(const std::string& command);
  // One replanning round for an event text: an object it names with
  // "fell"/"dropped" is observed on the floor (at the point it names, if any).
  bool event(const std::string& text);

  const std::vector<SessionRound>& rounds() const { return rounds_; }

 private:
  bool run(const std::string& command, const nlohmann::json& events, const std::string& origin, bool replanning);

  const scenario::Scenario& scenario_;
  Planner planner_;
  Planner::Ask ask_;
  Belief belief_;
  Mission mission_;
  std::vector<SessionRound> rounds_;
  int events_ = 0;
};

// An observation from an event's text: the first object it names, on the
// floor when the text says it fell/dropped, at the first point it names.
std::vector<Observation> observations_from(const std::string& text, const scenario::Scenario& scenario);

}  // namespace comuros::task_manager
