#include "comuros/planning/partial_order.h"

#include <algorithm>
#include <set>
#include <unordered_map>
#include <vector>

namespace comuros::planning {

PartialOrder deorder(const Problem& pb, const std::vector<int>& plan) {
  const int n = static_cast<int>(plan.size());
  auto act = [&](int pos) -> const GroundAction& { return pb.actions[static_cast<std::size_t>(plan[static_cast<std::size_t>(pos)])]; };
  auto adds = [&](int pos, int f) {
    const auto& a = act(pos).add;
    return std::find(a.begin(), a.end(), f) != a.end();
  };
  auto achiever = [&](int f, int before) {
    for (int j = before - 1; j >= 0; --j)
      if (adds(j, f)) return j;
    return -1;
  };

  PartialOrder po;
  std::vector<std::set<int>> after(static_cast<std::size_t>(n));
  auto order = [&](int first, int second) {
    if (first >= 0 && second >= 0 && second < n && first != second) after[static_cast<std::size_t>(second)].insert(first);
  };

  // Causal links of preconditions.
  for (int i = 0; i < n; ++i)
    for (int f : act(i).pre) po.links.push_back({achiever(f, i), f, i, -1});
  // Causal links of goal conditions (the alternative that holds at the end).
  State final_state = pb.init;
  for (int i = 0; i < n; ++i) {
    for (int d : act(i).del) final_state.reset(d);
    for (int f : act(i).add) final_state.set(f);
  }
  for (std::size_t g = 0; g < pb.goals.size(); ++g)
    for (const auto& cond : pb.goals[g])
      for (const auto& alt : cond.alternatives)
        if (final_state.contains_all(alt)) {
          for (int f : alt) po.links.push_back({achiever(f, n), f, kGoalEnd, static_cast<int>(g)});
          break;
        }

  for (const auto& l : po.links) order(l.from, l.to);
  // Threats: a deleter of a linked fact goes before the achiever or after the
  // consumer. The deleters of each fact are indexed once: a motion deletes
  // at(robot, *) for every entity, so scanning every action's deletes for
  // every link was most of the deordering of a plan for a large team.
  std::unordered_map<int, std::vector<int>> deleters;  // fact -> positions deleting it, in plan order
  for (int k = 0; k < n; ++k)
    for (int f : act(k).del) deleters[f].push_back(k);
  for (const auto& l : po.links) {
    const auto found = deleters.find(l.fact);
    if (found == deleters.end()) continue;
    for (int k : found->second) {
      if (k == l.from || k == l.to) continue;
      if (k < l.from) order(k, l.from);
      else if (l.to != kGoalEnd && k > l.to) order(l.to, k);
    }
  }
  // Each robot executes its actions one after the other.
  for (int i = 0; i < n; ++i) {
    if (act(i).robot.empty()) continue;
    for (int j = i - 1; j >= 0; --j)
      if (act(j).robot == act(i).robot) {
        order(j, i);
        break;
      }
  }

  po.after.resize(static_cast<std::size_t>(n));
  po.precedes.assign(static_cast<std::size_t>(n), std::vector<char>(static_cast<std::size_t>(n), 0));
  for (int i = 0; i < n; ++i) {
    po.after[static_cast<std::size_t>(i)].assign(after[static_cast<std::size_t>(i)].begin(), after[static_cast<std::size_t>(i)].end());
    for (int j : after[static_cast<std::size_t>(i)]) po.precedes[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)] = 1;
  }
  // Transitive closure (all edges go forward in plan order).
  for (int i = 0; i < n; ++i)
    for (int j : po.after[static_cast<std::size_t>(i)])
      for (int k = 0; k < n; ++k)
        if (po.precedes[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)]) po.precedes[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] = 1;

  // Causal support and completing action per goal.
  po.support.resize(pb.goals.size());
  po.completing.assign(pb.goals.size(), -1);
  for (std::size_t g = 0; g < pb.goals.size(); ++g) {
    std::set<int> seen;
    std::vector<int> todo;
    for (const auto& l : po.links)
      if (l.to == kGoalEnd && l.goal == static_cast<int>(g) && l.from >= 0) todo.push_back(l.from);
    while (!todo.empty()) {
      int p = todo.back();
      todo.pop_back();
      if (!seen.insert(p).second) continue;
      for (const auto& l : po.links)
        if (l.to == p && l.from >= 0) todo.push_back(l.from);
    }
    // The completing action: the last real action achieving a condition of the goal
    // (directly, or through its milestones).
    for (int p : seen) {
      const auto& a = act(p);
      if (a.milestone_goal == static_cast<int>(g)) {
        for (const auto& l : po.links)
          if (l.to == p && l.from >= 0 && act(l.from).milestone_goal < 0) po.completing[g] = std::max(po.completing[g], l.from);
      }
    }
    for (const auto& l : po.links)
      if (l.to == kGoalEnd && l.goal == static_cast<int>(g) && l.from >= 0 && act(l.from).milestone_goal < 0)
        po.completing[g] = std::max(po.completing[g], l.from);
    po.support[g].assign(seen.begin(), seen.end());
  }
  return po;
}

}  // namespace comuros::planning
