// Relaxed-plan heuristic (h_FF over h_add best supporters).
// Why: guides the best-first search, and tells which goal facts are not even
// reachable when delete effects are ignored (the cheap infeasibility test).
#pragma once

#include <limits>
#include <vector>

#include "comuros/planning/grounding.h"

namespace comuros::planning {

constexpr double kUnreachable = std::numeric_limits<double>::infinity();

class RelaxedHeuristic {
 public:
  // Over all actions of the problem, or over `actions` only (ids; see relevance.h).
  explicit RelaxedHeuristic(const Problem& problem);
  RelaxedHeuristic(const Problem& problem, std::vector<int> actions);

  // h_add cost of every fact from `state` (kUnreachable when unreachable).
  // Over a subset of the actions, only the facts they use or add and the
  // goals' facts get a cost; the others read kUnreachable. With the subset
  // relevant_actions(), a goal fact or a precondition of a relevant action
  // costs the same as over all actions (all its adders are relevant).
  const std::vector<double>& fact_costs(const State& state);
  // h_FF of all goal conditions of the problem from `state`.
  double evaluate(const State& state);

 private:
  const Problem& pb_;
  std::vector<int> actions_;  // the actions considered
  std::vector<int> facts_;    // the facts they can touch (all of them over every action)
  using Item = std::pair<double, int>;
  std::vector<Item> heap_;    // reused by each call, as are the three below
  std::vector<int> targets_, used_actions_, seen_facts_;
  std::vector<double> cost_;
  std::vector<int> supporter_;
  std::vector<int> missing_;  // per action: preconditions without a cost yet
  std::vector<char> done_, used_, seen_;
  std::vector<std::vector<int>> consumers_;  // fact -> actions having it as precondition
  std::vector<int> no_pre_;                  // actions without preconditions
};

}  // namespace comuros::planning
