#include "comuros/planning/search.h"

#include <algorithm>
#include <queue>
#include <unordered_set>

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
  // The cheapest node of each state seen, by index: the set looks states up
  // in `nodes` rather than keeping a copy of each (a team's states are
  // kilobytes; thousands are generated).
  struct ByState {
    using is_transparent = void;
    const std::vector<Node>* nodes;
    const State& state(int n) const { return (*nodes)[static_cast<std::size_t>(n)].state; }
    std::size_t operator()(int n) const { return state(n).hash(); }
    std::size_t operator()(const State& s) const { return s.hash(); }
    bool operator()(int a, int b) const { return state(a) == state(b); }
    bool operator()(int a, const State& b) const { return state(a) == b; }
    bool operator()(const State& a, int b) const { return a == state(b); }
  };
  const ByState by_state{&nodes};
  std::unordered_set<int, ByState, ByState> best(0, by_state, by_state);
  // Keeps `node` as the cheapest of its state (the caller checked it is cheaper).
  auto note_best = [&](int node) {
    if (auto it = best.find(nodes[static_cast<std::size_t>(node)].state); it != best.end()) best.erase(it);
    best.insert(node);
  };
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
  note_best(0);
  open.push({h0, 0.0, order++, 0});

  while (!open.empty()) {
    Entry e = open.top();
    open.pop();
    const Node node = nodes[static_cast<std::size_t>(e.node)];  // a copy: `nodes` grows below
    if (node.g > nodes[static_cast<std::size_t>(*best.find(node.state))].g) continue;  // stale entry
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
      auto it = best.find(next);
      if (it != best.end() && nodes[static_cast<std::size_t>(*it)].g <= g) continue;
      double h = heuristic.evaluate(next);
      if (h == kUnreachable) continue;
      nodes.push_back({std::move(next), g, e.node, a});
      note_best(static_cast<int>(nodes.size() - 1));
      ++result.generated;
      open.push({g + h, g, order++, static_cast<int>(nodes.size() - 1)});
    }
  }
  return result;
}

}  // namespace comuros::planning
