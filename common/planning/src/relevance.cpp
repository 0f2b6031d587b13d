#include "comuros/planning/relevance.h"

namespace comuros::planning {

std::vector<int> relevant_actions(const Problem& pb) {
  std::vector<std::vector<int>> adders(pb.facts.size());
  for (std::size_t a = 0; a < pb.actions.size(); ++a)
    for (int f : pb.actions[a].add) adders[static_cast<std::size_t>(f)].push_back(static_cast<int>(a));

  std::vector<char> fact_relevant(pb.facts.size(), 0), action_relevant(pb.actions.size(), 0);
  std::vector<int> work;
  auto want = [&](int f) {
    if (fact_relevant[static_cast<std::size_t>(f)] != 0) return;
    fact_relevant[static_cast<std::size_t>(f)] = 1;
    work.push_back(f);
  };
  for (const auto& conds : pb.goals)
    for (const auto& cond : conds)
      for (const auto& alt : cond.alternatives)
        for (int f : alt) want(f);
  while (!work.empty()) {
    const int f = work.back();
    work.pop_back();
    for (int a : adders[static_cast<std::size_t>(f)]) {
      if (action_relevant[static_cast<std::size_t>(a)] != 0) continue;
      action_relevant[static_cast<std::size_t>(a)] = 1;
      for (int p : pb.actions[static_cast<std::size_t>(a)].pre) want(p);
    }
  }
  std::vector<int> out;
  for (std::size_t a = 0; a < pb.actions.size(); ++a)
    if (action_relevant[a] != 0) out.push_back(static_cast<int>(a));
  return out;
}

}  // namespace comuros::planning
