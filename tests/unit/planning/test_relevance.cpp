// Backward relevance: which ground actions can contribute to the goals, and
// that searching over those only finds the same plans.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "comuros/planning/heuristic.h"
#include "comuros/planning/relevance.h"
#include "comuros/planning/search.h"
#include "test_support.h"

namespace comuros::planning {
namespace {

int fact(Problem& pb, const std::string& name) { return pb.facts.intern({name, {}}); }

GroundAction action(const std::string& robot, std::vector<int> pre, std::vector<int> add) {
  GroundAction a;
  a.robot = robot;
  a.pre = std::move(pre);
  a.add = std::move(add);
  return a;
}

// a -> b -> c is the way to the goal c; a -> d -> e leads elsewhere.
Problem chain() {
  Problem pb;
  const int a = fact(pb, "a"), b = fact(pb, "b"), c = fact(pb, "c"), d = fact(pb, "d"), e = fact(pb, "e");
  pb.actions = {action("r", {a}, {b}), action("r", {b}, {c}), action("r", {a}, {d}), action("r", {d}, {e})};
  pb.goals = {{Condition{{{c}}}}};
  pb.init = State(pb.facts.size());
  pb.init.set(a);
  return pb;
}

TEST(Relevance, KeepsTheActionsLeadingToTheGoalAndDropsTheOthers) {
  EXPECT_EQ(relevant_actions(chain()), (std::vector<int>{0, 1}));
}

TEST(Relevance, EveryAlternativeOfAConditionIsRelevant) {
  Problem pb = chain();
  const int e = *pb.facts.find({"e", {}});
  pb.goals[0][0].alternatives.push_back({e});  // c, or else e
  EXPECT_EQ(relevant_actions(pb), (std::vector<int>{0, 1, 2, 3}));
}

TEST(Relevance, AnActionIsRelevantThroughAnyOfItsEffects) {
  Problem pb = chain();
  const int a = *pb.facts.find({"a", {}}), c = *pb.facts.find({"c", {}});
  const int f = fact(pb, "f");
  pb.actions.push_back(action("r", {a}, {f, c}));  // also reaches c, with a side effect
  EXPECT_EQ(relevant_actions(pb), (std::vector<int>{0, 1, 4}));
}

TEST(Relevance, WithoutGoalsNothingIsRelevant) {
  Problem pb = chain();
  pb.goals.clear();
  EXPECT_TRUE(relevant_actions(pb).empty());
}

World team_world(int robots) {
  nlohmann::json ctx = testing::fixture("hardware_experiment_context.json");
  nlohmann::json waffle;
  for (const auto& r : ctx["robots"])
    if (r["name"] == "waffle") waffle = r;
  for (int i = 0; i < robots; ++i) {
    nlohmann::json r = waffle;
    r["name"] = "bot_" + std::to_string(i);
    r["aliases"] = nlohmann::json::array();
    r["state"]["pose"] = {static_cast<double>(i), -3.0, 0.0};
    r["state"]["busy"] = false;
    ctx["robots"].push_back(r);
  }
  auto w = load_world(ctx, true);
  if (!w) throw std::runtime_error(w.error().describe());
  apply_observations(*w);
  return *w;
}

TEST(Relevance, AGoalNamingOneRobotOfATeamNeedsOnlyThatRobotsActions) {
  World w = team_world(12);
  Problem pb = ground(w, {{{testing::go_to("bot_3", "bottle")}}}, {});
  const std::vector<int> relevant = relevant_actions(pb);
  ASSERT_FALSE(relevant.empty());
  EXPECT_LT(relevant.size() * 20, pb.actions.size()) << relevant.size() << " of " << pb.actions.size();
  for (int a : relevant) EXPECT_EQ(pb.actions[static_cast<std::size_t>(a)].robot, "bot_3") << pb.actions[static_cast<std::size_t>(a)].label();
}

TEST(Relevance, TheHeuristicOverTheRelevantActionsIsTheHeuristicOverAll) {
  World w = team_world(6);
  Problem pb = ground(w, testing::recovery_goals(), {});
  RelaxedHeuristic all(pb);
  RelaxedHeuristic relevant(pb, relevant_actions(pb));
  EXPECT_EQ(all.evaluate(pb.init), relevant.evaluate(pb.init));
  // Each relevant fact (a goal's, or a precondition of a relevant action)
  // costs the same over all actions: all its adders are relevant. (The
  // subset's heuristic scans only the facts its actions touch.)
  const std::vector<double> all_costs = all.fact_costs(pb.init);
  const std::vector<double> relevant_costs = relevant.fact_costs(pb.init);
  std::vector<int> relevant_facts;
  for (const auto& conds : pb.goals)
    for (const auto& cond : conds)
      for (const auto& alt : cond.alternatives) relevant_facts.insert(relevant_facts.end(), alt.begin(), alt.end());
  for (int a : relevant_actions(pb)) {
    const auto& pre = pb.actions[static_cast<std::size_t>(a)].pre;
    relevant_facts.insert(relevant_facts.end(), pre.begin(), pre.end());
  }
  ASSERT_FALSE(relevant_facts.empty());
  for (int f : relevant_facts) {
    EXPECT_EQ(all_costs[static_cast<std::size_t>(f)], relevant_costs[static_cast<std::size_t>(f)]) << pb.facts.atom(f).str();
  }
  SearchResult r = search(pb, 10000);
  ASSERT_TRUE(r.solved);
  State s = pb.init;
  for (int a : r.plan) {
    EXPECT_EQ(all.evaluate(s), relevant.evaluate(s));
    const auto& act = pb.actions[static_cast<std::size_t>(a)];
    for (int d : act.del) s.reset(d);
    for (int x : act.add) s.set(x);
  }
  EXPECT_TRUE(goals_hold(pb, s));
  EXPECT_EQ(r.plan.size(), 8u);  // the recovery's optimal plan; the six extra robots change nothing
}

TEST(Relevance, DeletesGroundedForTheRelevantActionsOnlyAreTheirWholeDeletes) {
  World w = team_world(6);
  const auto goals = testing::recovery_goals();
  const Problem whole = ground(w, goals, {});
  GroundingOptions options;
  options.relevant_deletes_only = true;
  const Problem lean = ground(w, goals, options);
  EXPECT_FALSE(whole.relevant_deletes_only);
  EXPECT_TRUE(lean.relevant_deletes_only);
  ASSERT_EQ(lean.actions.size(), whole.actions.size());
  const std::vector<int> relevant = relevant_actions(whole);
  EXPECT_EQ(relevant_actions(lean), relevant);
  std::vector<char> is_relevant(whole.actions.size(), 0);
  for (int a : relevant) is_relevant[static_cast<std::size_t>(a)] = 1;
  std::size_t skipped = 0;
  for (std::size_t a = 0; a < whole.actions.size(); ++a) {
    EXPECT_EQ(lean.actions[a].pre, whole.actions[a].pre) << whole.actions[a].label();
    EXPECT_EQ(lean.actions[a].add, whole.actions[a].add) << whole.actions[a].label();
    if (is_relevant[a] != 0) {
      EXPECT_EQ(lean.actions[a].del, whole.actions[a].del) << whole.actions[a].label();
    } else {
      EXPECT_TRUE(lean.actions[a].del.empty()) << whole.actions[a].label();
      skipped += whole.actions[a].del.size();
    }
  }
  EXPECT_GT(skipped, 0u);  // the six idle robots' motions delete something
  // And the search finds the same plan on either.
  const SearchResult on_whole = search(whole, 10000), on_lean = search(lean, 10000);
  ASSERT_TRUE(on_whole.solved);
  EXPECT_EQ(on_lean.plan, on_whole.plan);
}

}  // namespace
}  // namespace comuros::planning
