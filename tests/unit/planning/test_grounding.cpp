// Grounding: initial facts from poses and observations, static facts from
// properties, actions pruned or split by static preconditions.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "comuros/planning/domain.h"
#include "comuros/planning/grounding.h"
#include "test_support.h"

namespace comuros::planning {
namespace {

World canonical_world() {
  auto w = load_world(testing::fixture("hardware_experiment_context.json"), true);
  if (!w) throw std::runtime_error(w.error().describe());
  apply_observations(*w);
  return *w;
}

bool holds(const Problem& pb, const Atom& a) {
  auto id = pb.facts.find(a);
  return id && pb.init.test(*id);
}

const GroundAction* find_action(const Problem& pb, const std::string& label) {
  for (const auto& a : pb.actions)
    if (a.label() == label) return &a;
  return nullptr;
}

TEST(Grounding, ObservationOverridesTheObjectAndTheCarrier) {
  World w = canonical_world();
  Problem pb = ground(w, {}, {});
  EXPECT_TRUE(holds(pb, {"on_floor", {"green_object"}}));
  EXPECT_FALSE(holds(pb, {"on", {"green_object", "robot_dog"}}));
  EXPECT_TRUE(holds(pb, {"standing", {"robot_dog"}}));
  EXPECT_TRUE(holds(pb, {"hand_empty", {"waffle"}}));
  // robot_dog at (1.9, 0) is 0.38 m from the object: within 0.35 + 0.25.
  EXPECT_TRUE(holds(pb, {"at", {"robot_dog", "green_object"}}));
  EXPECT_FALSE(holds(pb, {"at", {"waffle", "green_object"}}));
}

TEST(Grounding, WithoutObservationTheCarrierHoldsTheObject) {
  auto w = load_world(testing::fixture("hardware_experiment_context.json"), true);
  ASSERT_TRUE(w.has_value());
  w->events.clear();
  Problem pb = ground(*w, {}, {});
  EXPECT_TRUE(holds(pb, {"on", {"green_object", "robot_dog"}}));
  EXPECT_FALSE(holds(pb, {"on_floor", {"green_object"}}));
}

TEST(Grounding, StaticFactsComeFromProperties) {
  World w = canonical_world();
  auto s = static_facts(w);
  EXPECT_TRUE(s.count("has_arm(waffle)"));
  EXPECT_TRUE(s.count("has_carrier(robot_dog)"));
  EXPECT_FALSE(s.count("has_arm(burger)"));
  EXPECT_TRUE(s.count("has_camera(burger)"));
  EXPECT_FALSE(s.count("has_camera(robot_dog)"));  // camera_range_m 0
  EXPECT_TRUE(s.count("can_lift(waffle,green_object)"));
  EXPECT_FALSE(s.count("can_lift(burger,green_object)"));
  EXPECT_TRUE(s.count("place(home)"));
}

TEST(Grounding, StaticPreconditionsPruneAndDisjunctionsChoose) {
  World w = canonical_world();
  PlanningGoal g;
  Clause c;
  c.verb = Verb::kCarry;
  c.robot = "robot_dog";
  c.object = "green_object";
  c.target = "(4,0)";
  g.clauses = {c};
  Problem pb = ground(w, {g}, {});
  // place_on a carrier needs sitting(target); on a place it needs nothing more.
  const GroundAction* on_dog = find_action(pb, "place_on(waffle, green_object, robot_dog)");
  ASSERT_NE(on_dog, nullptr);
  auto sitting = pb.facts.find({"sitting", {"robot_dog"}});
  ASSERT_TRUE(sitting.has_value());
  EXPECT_NE(std::find(on_dog->pre.begin(), on_dog->pre.end(), *sitting), on_dog->pre.end());
  const GroundAction* at_home = find_action(pb, "place_on(waffle, green_object, home)");
  ASSERT_NE(at_home, nullptr);
  EXPECT_EQ(at_home->pre.size(), 2u);  // holding + at
  EXPECT_EQ(find_action(pb, "place_on(waffle, green_object, burger)"), nullptr);  // burger has no carrier
  EXPECT_EQ(find_action(pb, "pick(burger, green_object)"), nullptr);              // no such primitive
  EXPECT_EQ(find_action(pb, "go_to(waffle, waffle)"), nullptr);                   // never to itself
  EXPECT_NE(find_action(pb, "carry_to(robot_dog, green_object, (4,0))"), nullptr);  // goal points are constants
}

TEST(Grounding, WildcardDeletesAreExpanded) {
  World w = canonical_world();
  Problem pb = ground(w, {}, {});
  const GroundAction* go = find_action(pb, "go_to(waffle, bottle)");
  ASSERT_NE(go, nullptr);
  auto at_green = pb.facts.find({"at", {"waffle", "green_object"}});
  auto at_bottle = pb.facts.find({"at", {"waffle", "bottle"}});
  auto dog_at_waffle = pb.facts.find({"at", {"robot_dog", "waffle"}});
  ASSERT_TRUE(at_green && at_bottle && dog_at_waffle);
  EXPECT_NE(std::find(go->del.begin(), go->del.end(), *at_green), go->del.end());
  EXPECT_NE(std::find(go->del.begin(), go->del.end(), *dog_at_waffle), go->del.end());
  EXPECT_EQ(std::find(go->del.begin(), go->del.end(), *at_bottle), go->del.end());  // add wins
}

// The deletes are found through an index of the facts; they must be exactly
// the facts a scan of all facts matches, less the action's own adds.
TEST(Grounding, EachDeleteIsEveryMatchingFactButTheAdds) {
  World w = canonical_world();
  Problem pb = ground(w, {}, {});
  std::size_t checked = 0;
  for (const auto& a : pb.actions) {
    if (a.primitive == nullptr) continue;
    std::set<int> expected;
    for (const auto& pattern : a.primitive->del)
      for (std::size_t f = 0; f < pb.facts.size(); ++f)
        if (matches(pattern, a.robot, a.args, pb.facts.atom(static_cast<int>(f))) &&
            std::find(a.add.begin(), a.add.end(), static_cast<int>(f)) == a.add.end())
          expected.insert(static_cast<int>(f));
    EXPECT_EQ(std::set<int>(a.del.begin(), a.del.end()), expected) << a.label();
    EXPECT_EQ(a.del.size(), expected.size()) << a.label() << ": a fact deleted twice";
    checked += a.primitive->del.empty() ? 0 : 1;
  }
  EXPECT_GT(checked, 10u);
}

TEST(Grounding, UnavailableAndFrozenRobotsDoNotAct) {
  World w = canonical_world();
  w.robots[2].available = false;
  Problem pb = ground(w, {}, {{"waffle"}, false, std::nullopt});
  for (const auto& a : pb.actions) {
    EXPECT_NE(a.robot, "burger");
    EXPECT_NE(a.robot, "waffle");
  }
}

// The same actions as in the whole problem, with the same conditions and
// effects (as atoms: fact ids depend on what else was grounded).
TEST(Grounding, OnlyTheGivenCallsAreGroundedAndEachAsInTheWholeProblem) {
  World w = canonical_world();
  const Problem whole = ground(w, {}, {});
  GroundingOptions options;
  options.only = std::set<ActionKey>{{"waffle", "go_to", {"green_object"}}, {"robot_dog", "sit", {}},
                                     {"waffle", "pick", {"green_object"}}};
  const Problem part = ground(w, {}, options);
  auto atoms = [](const Problem& pb, const std::vector<int>& ids) {
    std::set<std::string> out;
    for (int f : ids) out.insert(pb.facts.atom(f).str());
    return out;
  };
  std::set<std::string> labels;
  for (const GroundAction& action : part.actions) {
    labels.insert(action.label());
    const GroundAction* same = find_action(whole, action.label());
    ASSERT_NE(same, nullptr) << action.label();
    EXPECT_EQ(atoms(part, action.pre), atoms(whole, same->pre)) << action.label();
    EXPECT_EQ(atoms(part, action.add), atoms(whole, same->add)) << action.label();
    // A delete of the whole problem that is missing here is of a fact no
    // action here adds and that does not hold at the start.
    const std::set<std::string> deleted_here = atoms(part, action.del);
    for (int f : same->del) {
      const Atom& deleted = whole.facts.atom(f);
      if (deleted_here.count(deleted.str()) > 0) continue;
      EXPECT_FALSE(part.facts.find(deleted).has_value()) << action.label() << " keeps " << deleted.str();
    }
  }
  EXPECT_EQ(labels, (std::set<std::string>{"go_to(waffle, green_object)", "sit(robot_dog)", "pick(waffle, green_object)"}));
  auto initial = [](const Problem& pb) {
    std::set<std::string> out;
    for (std::size_t f = 0; f < pb.facts.size(); ++f)
      if (pb.init.test(static_cast<int>(f))) out.insert(pb.facts.atom(static_cast<int>(f)).str());
    return out;
  };
  EXPECT_EQ(initial(part), initial(whole));
}

}  // namespace
}  // namespace comuros::planning
