#include "comuros/planning/search.h"

#include <algorithm>
#include <queue>
#include <unordered_map>

#include "comuros/planning/heuristic.h"
#include "comuros/planning/relevance.h"

namespace comuros::planning {

bool goals_hold(const Problem& pb, const State& s) {
  for (const auto& conds : pb.goals)
    for (const auto& cond : conds) {
      bool ok = false;
      for (const auto& alt : cond.alternatives)
        if (s.contains_all(alt)) {
          ok = true;
          break;
        }
      if (!ok) return false;
    }
  return true;
}

SearchResult search(const Problem& pb, std::size_t node_limit) {
  SearchResult result;
  // Only the actions that can contribute to the goals are tried (relevance.h).
  const std::vector<int> actions = relevant_actions(pb);
  RelaxedHeuristic heuristic(pb, actions);
  struct Node {
    State state;
    double g;
    int parent;
    int action;
  };
  std::vector<Node> nodes;
  std::unordered_map<State, double, StateHash> best_g;
  struct Entry {
    double f, g;
    std::size_t order;
    int node;
  };
  auto worse = [](const Entry& a, const Entry& b) {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;  // prefer deeper
    return a.order > b.order;          // then FIFO: deterministic
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(worse)> open(worse);
  std::size_t order = 0;

  double h0 = heuristic.evaluate(pb.init);
  if (h0 == kUnreachable) return result;
  nodes.push_back({pb.init, 0.0, -1, -1});
  best_g[pb.init] = 0.0;
  open.push({h0, 0.0, order++, 0});

  while (!open.empty()) {
    Entry e = open.top();
    open.pop();
    const Node node = nodes[static_cast<std::size_t>(e.node)];
    if (node.g > best_g[node.state]) continue;  // stale entry
    if (goals_hold(pb, node.state)) {
      result.solved = true;
      for (int n = e.node; nodes[static_cast<std::size_t>(n)].parent >= 0; n = nodes[static_cast<std::size_t>(n)].parent)
        result.plan.push_back(nodes[static_cast<std::size_t>(n)].action);
      std::reverse(result.plan.begin(), result.plan.end());
      return result;
    }
    if (++result.expanded > node_limit) {
      result.node_limit_hit = true;
      return result;
    }
    for (int a : actions) {
      const GroundAction& act = pb.actions[static_cast<std::size_t>(a)];
      if (!node.state.contains_all(act.pre)) continue;
      State next = node.state;
      for (int d : act.del) next.reset(d);
      for (int f : act.add) next.set(f);
      if (next == node.state) continue;
      double g = node.g + act.cost;
      auto it = best_g.find(next);
      if (it != best_g.end() && it->second <= g) continue;
      double h = heuristic.evaluate(next);
      if (h == kUnreachable) continue;
      best_g[next] = g;
      nodes.push_back({std::move(next), g, e.node, a});
      ++result.generated;
      open.push({g + h, g, order++, static_cast<int>(nodes.size() - 1)});
    }
  }
  return result;
}

}  // namespace comuros::planning
