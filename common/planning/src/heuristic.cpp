#include "comuros/planning/heuristic.h"

#include <numeric>
#include <queue>

namespace comuros::planning {

namespace {

std::vector<int> all_actions(const Problem& pb) {
  std::vector<int> ids(pb.actions.size());
  std::iota(ids.begin(), ids.end(), 0);
  return ids;
}

}  // namespace

RelaxedHeuristic::RelaxedHeuristic(const Problem& problem) : RelaxedHeuristic(problem, all_actions(problem)) {}

RelaxedHeuristic::RelaxedHeuristic(const Problem& problem, std::vector<int> actions)
    : pb_(problem), actions_(std::move(actions)) {
  consumers_.resize(pb_.facts.size());
  for (int a : actions_) {
    const GroundAction& act = pb_.actions[static_cast<std::size_t>(a)];
    if (act.pre.empty()) no_pre_.push_back(a);
    for (int f : act.pre) consumers_[static_cast<std::size_t>(f)].push_back(a);
  }
  missing_.assign(pb_.actions.size(), 0);
  used_.assign(pb_.actions.size(), 0);
  seen_.assign(pb_.facts.size(), 0);
}

const std::vector<double>& RelaxedHeuristic::fact_costs(const State& state) {
  const std::size_t n = pb_.facts.size();
  cost_.assign(n, kUnreachable);
  supporter_.assign(n, -1);
  done_.assign(n, 0);
  // Generalised Dijkstra: an action fires when its last precondition gets a cost.
  for (int a : actions_) missing_[static_cast<std::size_t>(a)] = static_cast<int>(pb_.actions[static_cast<std::size_t>(a)].pre.size());
  using Item = std::pair<double, int>;
  std::vector<Item> heap;
  for (std::size_t f = 0; f < n; ++f)
    if (state.test(static_cast<int>(f))) {
      cost_[f] = 0.0;
      heap.push_back({0.0, static_cast<int>(f)});
    }
  // Heapified at once rather than pushed one by one.
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue(std::greater<>{}, std::move(heap));
  auto fire = [&](int a) {
    const auto& act = pb_.actions[static_cast<std::size_t>(a)];
    double c = act.cost;
    for (int p : act.pre) c += cost_[static_cast<std::size_t>(p)];
    for (int q : act.add) {
      auto qi = static_cast<std::size_t>(q);
      if (c < cost_[qi]) {
        cost_[qi] = c;
        supporter_[qi] = a;
        queue.push({c, q});
      }
    }
  };
  for (int a : no_pre_) fire(a);
  while (!queue.empty()) {
    auto [c, f] = queue.top();
    queue.pop();
    auto fi = static_cast<std::size_t>(f);
    if (done_[fi] || c > cost_[fi]) continue;
    done_[fi] = 1;
    for (int a : consumers_[fi])
      if (--missing_[static_cast<std::size_t>(a)] == 0) fire(a);
  }
  return cost_;
}

double RelaxedHeuristic::evaluate(const State& state) {
  fact_costs(state);
  std::vector<int> targets;
  for (const auto& conds : pb_.goals) {
    for (const auto& cond : conds) {
      double best = kUnreachable;
      const std::vector<int>* best_alt = nullptr;
      for (const auto& alt : cond.alternatives) {
        double c = 0.0;
        for (int f : alt) c += cost_[static_cast<std::size_t>(f)];
        if (c < best) {
          best = c;
          best_alt = &alt;
        }
      }
      if (best_alt == nullptr) return kUnreachable;
      targets.insert(targets.end(), best_alt->begin(), best_alt->end());
    }
  }
  // Extract the relaxed plan from best supporters and count its cost; the
  // marks are cleared again through the lists of what was marked.
  std::vector<int> used_actions, seen_facts;
  double h = 0.0;
  while (!targets.empty()) {
    int f = targets.back();
    targets.pop_back();
    auto fi = static_cast<std::size_t>(f);
    if (seen_[fi] || state.test(f)) continue;
    seen_[fi] = 1;
    seen_facts.push_back(f);
    int a = supporter_[fi];
    if (a < 0) {
      h = kUnreachable;
      break;
    }
    auto ai = static_cast<std::size_t>(a);
    if (used_[ai]) continue;
    used_[ai] = 1;
    used_actions.push_back(a);
    h += pb_.actions[ai].cost;
    for (int p : pb_.actions[ai].pre) targets.push_back(p);
  }
  for (int f : seen_facts) seen_[static_cast<std::size_t>(f)] = 0;
  for (int a : used_actions) used_[static_cast<std::size_t>(a)] = 0;
  return h;
}

}  // namespace comuros::planning
