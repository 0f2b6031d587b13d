// Best-first (A*) search over ground actions with the relaxed-plan heuristic.
// Why: finds a short total-order plan achieving all goal conditions; the
// partial-order analysis then recovers what may run in parallel.
#pragma once

#include <cstddef>
#include <vector>

#include "comuros/planning/grounding.h"

namespace comuros::planning {

struct SearchResult {
  bool solved = false;
  bool node_limit_hit = false;  // gave up: more than node_limit expansions
  std::vector<int> plan;        // action indices in execution order (milestones included)
  std::size_t expanded = 0;
  std::size_t generated = 0;
};

// A* with f = g + h_FF, ties broken towards deeper nodes; duplicate states
// are detected by hashing; only relevant actions are tried (relevance.h).
// Stops after `node_limit` expansions.
SearchResult search(const Problem& problem, std::size_t node_limit);

// Whether every goal condition holds in `state`.
bool goals_hold(const Problem& problem, const State& state);

}  // namespace comuros::planning
