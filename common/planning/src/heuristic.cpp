#include "comuros/planning/heuristic.h"

#include <algorithm>
#include <functional>
#include <numeric>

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
  const std::size_t n = pb_.facts.size();
  consumers_.resize(n);
  std::vector<char> wanted(n, 0);
  for (int a : actions_) {
    const GroundAction& act = pb_.actions[static_cast<std::size_t>(a)];
    if (act.pre.empty()) no_pre_.push_back(a);
    for (int f : act.pre) {
      consumers_[static_cast<std::size_t>(f)].push_back(a);
      wanted[static_cast<std::size_t>(f)] = 1;
    }
    for (int f : act.add) wanted[static_cast<std::size_t>(f)] = 1;
  }
  for (const auto& conds : pb_.goals)
    for (const auto& cond : conds)
      for (const auto& alt : cond.alternatives)
        for (int f : alt) wanted[static_cast<std::size_t>(f)] = 1;
  // Over every action, every fact; over a subset, only the facts it touches.
  for (std::size_t f = 0; f < n; ++f)
    if (actions_.size() == pb_.actions.size() || wanted[f] != 0) facts_.push_back(static_cast<int>(f));
  missing_.assign(pb_.actions.size(), 0);
  used_.assign(pb_.actions.size(), 0);
  seen_.assign(n, 0);
  cost_.assign(n, kUnreachable);
  supporter_.assign(n, -1);
  done_.assign(n, 0);
}

const std::vector<double>& RelaxedHeuristic::fact_costs(const State& state) {
  // Only the facts this heuristic can touch are reset and scanned: a team of
  // N robots has O(N^2) facts, the actions relevant to its goals O(N).
  for (int f : facts_) {
    const auto fi = static_cast<std::size_t>(f);
    cost_[fi] = kUnreachable;
    supporter_[fi] = -1;
    done_[fi] = 0;
  }
  // Generalised Dijkstra: an action fires when its last precondition gets a cost.
  for (int a : actions_) missing_[static_cast<std::size_t>(a)] = static_cast<int>(pb_.actions[static_cast<std::size_t>(a)].pre.size());
  heap_.clear();
  for (int f : facts_)
    if (state.test(f)) {
      cost_[static_cast<std::size_t>(f)] = 0.0;
      heap_.push_back({0.0, f});
    }
  // A min-heap on the member vector (heapified at once; its storage is kept for the next call).
  const auto later = std::greater<>{};
  std::make_heap(heap_.begin(), heap_.end(), later);
  auto fire = [&](int a) {
    const auto& act = pb_.actions[static_cast<std::size_t>(a)];
    double c = act.cost;
    for (int p : act.pre) c += cost_[static_cast<std::size_t>(p)];
    for (int q : act.add) {
      auto qi = static_cast<std::size_t>(q);
      if (c < cost_[qi]) {
        cost_[qi] = c;
        supporter_[qi] = a;
        heap_.push_back({c, q});
        std::push_heap(heap_.begin(), heap_.end(), later);
      }
    }
  };
  for (int a : no_pre_) fire(a);
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    auto [c, f] = heap_.back();
    heap_.pop_back();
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
  std::vector<int>& targets = targets_;
  targets.clear();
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
  std::vector<int>& used_actions = used_actions_;
  std::vector<int>& seen_facts = seen_facts_;
  used_actions.clear();
  seen_facts.clear();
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
