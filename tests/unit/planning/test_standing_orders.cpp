// Standing orders ("give a kit to each survivor"), the give and search verbs,
// and priorities ("help survivor 3 first") in the builtin planner.
#include <gtest/gtest.h>

#include "comuros/planning/builtin.h"
#include "comuros/planning/command_parser.h"
#include "comuros/planning/event_relevance.h"
#include "comuros/planning/standing_orders.h"
#include "comuros/planning/verbs.h"
#include "comuros/planning/world.h"
#include "test_support.h"

namespace comuros::planning {
namespace {

using nlohmann::json;

// A quadruped with two kits on its back and a drone; `survivors` are known (found).
json context(const std::vector<std::string>& survivors) {
  json ctx = {{"command", ""}, {"events", json::array()}, {"goals", json::array()}, {"steps", json::array()}};
  ctx["robots"] = json::array(
      {{{"name", "quadruped"}, {"type", "quadruped"}, {"aliases", {"dog"}},
        {"state", {{"pose", {0, 0, 0}}, {"descriptors", {{"posture", "standing"}}}, {"carrying", {"kit_1", "kit_2"}},
                   {"holding", json::array()}, {"busy", false}, {"current_step", ""}, {"available", true}}}},
       {{"name", "drone"}, {"type", "drone"}, {"aliases", json::array()},
        {"state", {{"pose", {0, 1, 0}}, {"busy", false}, {"current_step", ""}, {"available", true}}}}});
  ctx["objects"] = json::array({{{"name", "kit_1"}, {"aliases", {"first aid kit", "kit 1"}}, {"mass_kg", 1.5}, {"on", "quadruped"}},
                                {{"name", "kit_2"}, {"aliases", {"first aid kit", "kit 2"}}, {"mass_kg", 1.5}, {"on", "quadruped"}}});
  double x = 2.0;
  for (const auto& s : survivors) {
    ctx["objects"].push_back({{"name", s}, {"aliases", {"survivor " + s.substr(s.size() - 1)}}, {"mass_kg", 70},
                              {"position", {x, 1.0}}, {"on", "floor"}});
    x += 2.0;
  }
  ctx["places"] = json::array({{{"name", "field"}, {"aliases", {"rubble field"}}, {"position", {3, 0}}}});
  return testing::with_types(ctx);
}

Lexicon lexicon_of(const json& ctx) {
  auto world = load_world(ctx, true);
  EXPECT_TRUE(world.has_value());
  return world->lexicon();
}

json plan_or_die(const json& ctx) {
  auto r = builtin_plan(ctx);
  EXPECT_TRUE(r.has_value()) << (r ? "" : r.error().describe());
  return r ? *r : json::object();
}

std::vector<std::string> tasks(const json& plan) {
  std::vector<std::string> out;
  for (const auto& s : plan["steps"])
    out.push_back(s["assignees"][0].get<std::string>() + ": " + (s["kind"] == "stop" ? "STOP" : s["task"].get<std::string>()));
  return out;
}

TEST(StandingOrders, GiveAndSearchParseAndRenderBack) {
  const Lexicon lex = lexicon_of(context({"survivor_1"}));
  auto give = parse_command("dog, leave the kit 2 with survivor 1", lex);
  ASSERT_EQ(give.size(), 1u);
  ASSERT_EQ(give[0].clauses.size(), 1u);
  EXPECT_EQ(give[0].clauses[0].verb, Verb::kGive);
  EXPECT_EQ(give[0].clauses[0].object, "kit_2");
  EXPECT_EQ(give[0].clauses[0].target, "survivor_1");
  EXPECT_EQ(render(give[0].clauses[0]), "give kit_2 to survivor_1");
  auto search = parse_command("drone search the rubble field for survivors", lex);
  ASSERT_EQ(search.size(), 1u);
  EXPECT_EQ(search[0].clauses[0].verb, Verb::kSearch);
  EXPECT_EQ(search[0].clauses[0].target, "field");
  EXPECT_EQ(render(search[0].clauses[0]), "search field");
  // "search for X" still looks for an object.
  EXPECT_EQ(parse_command("drone search for kit 1", lex)[0].clauses[0].verb, Verb::kFind);
}

TEST(StandingOrders, EachKindIsAStandingOrderNotATarget) {
  const Lexicon lex = lexicon_of(context({}));
  auto parsed = parse_command("quadruped give a first aid kit to each survivor found", lex);
  ASSERT_EQ(parsed.size(), 1u);
  ASSERT_TRUE(parsed[0].problem.empty()) << parsed[0].problem;
  const Clause& c = parsed[0].clauses[0];
  auto order = standing_order_of(c, "g1");
  ASSERT_TRUE(order.has_value());
  EXPECT_EQ(order->robot, "quadruped");
  EXPECT_EQ(order->kind, "survivor");
  EXPECT_EQ(order->object_words, "first aid kit");
  EXPECT_TRUE(clause_goal(c, "quadruped")->empty()) << "nothing to plan until survivors are found";
}

TEST(StandingOrders, TheDropOffIsAGiveAndCarryStaysACarry) {
  const json q = testing::robot_type("quadruped");
  std::vector<PrimitiveSchema> prims;
  for (const auto& p : q["primitives"]) prims.push_back(*parse_primitive(p, "quadruped"));
  Clause give;
  give.verb = Verb::kGive;
  give.object = "kit_1";
  give.target = "survivor_1";
  auto call = call_for_clause(give, "quadruped", prims);
  ASSERT_TRUE(call.has_value());
  EXPECT_EQ(call->primitive->name, "drop_off");
  Clause carry = give;
  carry.verb = Verb::kCarry;
  EXPECT_EQ(call_for_clause(carry, "quadruped", prims)->primitive->name, "carry_to");
}

TEST(StandingOrders, CommandWithoutSurvivorsPlansOnlyTheSearch) {
  json ctx = context({});
  ctx["command"] = "drone search the rubble field for survivors and quadruped give a first aid kit to each survivor";
  json plan = plan_or_die(ctx);
  ASSERT_EQ(plan["goals"].size(), 1u) << plan.dump(2);
  EXPECT_EQ(tasks(plan), std::vector<std::string>{"drone: search field"}) << plan.dump(2);
}

TEST(StandingOrders, FoundSurvivorsBecomeGoalsInTheOrderTheEventsName) {
  json ctx = context({"survivor_1", "survivor_2"});
  ctx["goals"] = json::array({{{"id", "g1"}, {"status", "IN_PROGRESS"}, {"assignees", {"drone"}},
                               {"text", "drone search the field and quadruped give a first aid kit to each survivor"}}});
  ctx["steps"] = json::array({{{"id", "t1"}, {"goal", "g1"}, {"assignees", {"drone"}}, {"task", "search field"}, {"status", "IN_PROGRESS"}}});
  ctx["robots"][1]["state"]["busy"] = true;
  ctx["robots"][1]["state"]["current_step"] = "t1";
  // survivor_2 was reported before survivor_1 (both in one round).
  ctx["events"] = json::array({{{"id", "e1"}, {"text", "found survivor_2"}, {"observation", {{"object", "survivor_2"}, {"on", "floor"}}}},
                               {{"id", "e2"}, {"text", "found survivor_1"}, {"observation", {{"object", "survivor_1"}, {"on", "floor"}}}}});
  json plan = plan_or_die(ctx);
  const std::vector<std::string> expected{"quadruped: give kit_1 to survivor_2", "quadruped: give kit_2 to survivor_1"};
  EXPECT_EQ(tasks(plan), expected) << plan.dump(2);
}

TEST(StandingOrders, NoKitLeftIsInfeasibleWithTheReason) {
  json ctx = context({"survivor_1", "survivor_2", "survivor_3"});
  ctx["command"] = "drone search the field and quadruped give a first aid kit to each survivor";
  json plan = plan_or_die(ctx);
  bool said = false;
  for (const auto& g : plan["goals"])
    said = said || (g["classification"] == "infeasible" &&
                    g["reason"].get<std::string>().find("no first aid kit left on quadruped for survivor_3") != std::string::npos);
  EXPECT_TRUE(said) << plan.dump(2);
}

TEST(StandingOrders, PriorityNamesTheEntityToServeFirst) {
  const Lexicon lex = lexicon_of(context({"survivor_1", "survivor_2", "survivor_3"}));
  EXPECT_EQ(priority_target("Survivor 3 seems more serious, help him first", lex), "survivor_3");
  EXPECT_EQ(priority_target("please prioritise survivor 2", lex), "survivor_2");
  EXPECT_FALSE(priority_target("first go to the field", lex).has_value());
  EXPECT_FALSE(priority_target("give kit 1 to survivor 1", lex).has_value());
}

TEST(StandingOrders, TheEventOfAFoundSurvivorIsRelevantWhileAnOrderWaits) {
  json ctx = context({"survivor_1"});
  ctx["goals"] = json::array({{{"id", "g1"}, {"status", "COMPLETED"}, {"assignees", {"drone"}},
                               {"text", "drone search the field and quadruped give a first aid kit to each survivor"}}});
  auto world = load_world(ctx, false);
  ASSERT_TRUE(world.has_value());
  EventInfo found;
  found.text = "found survivor_1 at (2.00, 1.00)";
  found.has_observation = true;
  found.obs_object = "survivor_1";
  found.obs_on = "floor";
  const Relevance r = classify_event(found, *world);
  EXPECT_TRUE(r.relevant) << r.reason;
  EXPECT_NE(r.reason.find("each survivor"), std::string::npos) << r.reason;
  world->goals.clear();
  EXPECT_FALSE(classify_event(found, *world).relevant);
}

}  // namespace
}  // namespace comuros::planning
