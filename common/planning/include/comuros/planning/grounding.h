// Grounding: the world + planning goals -> a STRIPS problem (ground facts,
// initial state, ground actions, goal conditions).
// Why: search and the partial-order analysis work on ids only; everything
// that depends on names, positions and properties is decided here.
//
// Static facts (derived, never changed by any primitive):
//   robot(X) object(X) place(X) point(X)         entity kinds
//   has_<p>(R)       a boolean property "has_<p>": true of R
//   has_camera(R)    camera_range_m > 0
//   can_lift(R, O)   O.mass_kg <= R.payload_kg (mass unknown: 0)
// Initial fluent facts from the state: at(R,E) when R is within
// approach_distance_m + 0.25 of entity E (0.3 m of a point), at(O,L) when an
// object is within 0.3 m of a place or point, on_floor(O), on(O,R) (carrier or
// a place), holding(R,O), hand_empty(R), standing(R)/sitting(R).
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "comuros/planning/command_parser.h"
#include "comuros/planning/facts.h"
#include "comuros/planning/world.h"

namespace comuros::planning {

struct GroundAction {
  std::string robot;      // "" for a milestone
  const PrimitiveSchema* primitive = nullptr;
  std::vector<std::string> args;
  std::vector<int> pre, add, del;
  bool motion = false;
  int milestone_goal = -1;  // >= 0: zero-cost marker "clause k of goal g reached"
  double cost = 1.0;
  std::string text;           // what a person is asked to do (human actions only)
  std::string label() const;  // "pick(waffle, green_object)"
};

// The person ("human") who takes over what no robot can do: one action per
// goal fact, expensive, so the search uses it only when robots cannot.
inline constexpr const char* kHuman = "human";
inline constexpr double kHumanActionCost = 50.0;
// The person does as little as possible: moving an object costs them more the
// farther it goes (putting the ball into the box next to it rather than carrying
// it to the goal; the robots do the rest).
inline constexpr double kHumanCostPerMetre = 10.0;
// "put blue_ball in box": what a person is asked to do to make `fact` true.
std::string human_task_text(const Atom& fact, const World& world);

// A goal condition holds when one alternative (a conjunction) holds.
struct Condition {
  std::vector<std::vector<int>> alternatives;
};

// One goal to plan: its clauses, all robots allowed to do it.
struct PlanningGoal {
  std::vector<Clause> clauses;  // in order; all but the last become milestones
};

struct Problem {
  FactTable facts;
  State init;
  std::vector<GroundAction> actions;
  std::vector<std::vector<Condition>> goals;  // per planning goal: all conditions must hold at the end
  std::set<std::string> static_facts;         // Atom::str() of true static facts
  std::set<std::string> fluent_preds;
  bool relevant_deletes_only = false;  // as grounded: an irrelevant action's `del` is empty
};

// One call of a primitive: who, which, with what.
struct ActionKey {
  std::string robot;
  std::string primitive;
  std::vector<std::string> args;
  auto operator<=>(const ActionKey&) const = default;
};

struct GroundingOptions {
  std::set<std::string> frozen;  // robots that may not act
  bool human = false;            // add the person's actions for the goal facts
  // When set, only these calls are grounded: checking given steps needs their
  // calls, not every action of the team (N robots ground O(N^2) motions).
  std::optional<std::set<ActionKey>> only;
  // Deletes only for the actions relevant to the goals (relevance.h), the
  // only ones a search tries or a plan holds: a motion deletes at(R, *) for
  // every entity, so a team of N grounds O(N^3) deletes for all of them.
  bool relevant_deletes_only = false;
};

Problem ground(const World& world, const std::vector<PlanningGoal>& goals, const GroundingOptions& options);

// Static facts of the world (exposed for diagnosis).
std::set<std::string> static_facts(const World& world);
std::set<std::string> fluent_predicates(const World& world);

}  // namespace comuros::planning
