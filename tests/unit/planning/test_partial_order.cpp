// Deordering: same-robot order, causal links and threats, nothing else.
#include <gtest/gtest.h>

#include "comuros/planning/partial_order.h"
#include "comuros/planning/search.h"
#include "test_support.h"

namespace comuros::planning {
namespace {

TEST(PartialOrder, RecoveryPlanOrdersOnlyWhatIsNeeded) {
  auto w = load_world(testing::fixture("hardware_experiment_context.json"), true);
  ASSERT_TRUE(w.has_value());
  apply_observations(*w);
  Clause go{Verb::kGo, "waffle", "", "bottle", false, "", "", ""};
  Clause carry{Verb::kCarry, "robot_dog", "green_object", "(4,0)", false, "", "", ""};
  Problem pb = ground(*w, {{{go}}, {{carry}}}, {});
  SearchResult r = search(pb, 10000);
  ASSERT_TRUE(r.solved);
  PartialOrder po = deorder(pb, r.plan);
  auto pos = [&](const std::string& label) {
    for (std::size_t i = 0; i < r.plan.size(); ++i)
      if (pb.actions[static_cast<std::size_t>(r.plan[i])].label() == label) return static_cast<int>(i);
    ADD_FAILURE() << "missing " << label;
    return 0;
  };
  auto before = [&](const std::string& a, const std::string& b) {
    return po.precedes[static_cast<std::size_t>(pos(a))][static_cast<std::size_t>(pos(b))] != 0;
  };
  const std::string sit = "sit(robot_dog)", pick = "pick(waffle, green_object)",
                    place = "place_on(waffle, green_object, robot_dog)", stand = "stand(robot_dog)",
                    carry_to = "carry_to(robot_dog, green_object, (4,0))", to_green = "go_to(waffle, green_object)",
                    to_bottle = "go_to(waffle, bottle)";
  EXPECT_TRUE(before(sit, place));        // causal: sitting(robot_dog)
  EXPECT_TRUE(before(place, stand));      // threat: stand deletes sitting(robot_dog)
  EXPECT_TRUE(before(stand, carry_to));   // causal: standing(robot_dog)
  EXPECT_TRUE(before(place, carry_to));   // causal: on(green_object, robot_dog)
  EXPECT_TRUE(before(place, to_bottle));  // same robot
  EXPECT_FALSE(before(sit, to_green));    // independent
  EXPECT_FALSE(before(to_green, sit));
  EXPECT_FALSE(before(sit, pick));
  EXPECT_FALSE(before(to_bottle, carry_to));
  EXPECT_FALSE(before(carry_to, to_bottle));
  // Goal support and completing actions.
  ASSERT_EQ(po.completing.size(), 2u);
  EXPECT_EQ(po.completing[0], pos(to_bottle));
  EXPECT_EQ(po.completing[1], pos(carry_to));
  auto in_support = [&](std::size_t g, const std::string& l) {
    return std::find(po.support[g].begin(), po.support[g].end(), pos(l)) != po.support[g].end();
  };
  EXPECT_TRUE(in_support(1, sit));
  EXPECT_TRUE(in_support(1, pick));
  EXPECT_FALSE(in_support(0, sit));
  EXPECT_TRUE(in_support(0, to_bottle));
}

}  // namespace
}  // namespace comuros::planning
