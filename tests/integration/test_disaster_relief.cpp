// The paper's disaster-relief simulation (`comuros demo --scenario
// disaster_relief`) and its re-prioritisation variant, offline, checked on
// what crossed DDS in what order: the drone's search, the survivors its camera
// found (classified events), and the quadruped's deliveries.
#include <gtest/gtest.h>

#include "demo_run.h"

namespace comuros {
namespace {

constexpr int kOk = DRIVER_OK;
const std::vector<std::string> kSurvivors{"survivor_1", "survivor_2", "survivor_3", "survivor_4"};

// Index of the first entry of this kind whose text contains `part`, from `from`; -1 if none.
long find_text(testing::Timeline& t, const std::string& what, const std::string& robot, const std::string& primitive,
               const std::string& part, long from = 0) {
  std::lock_guard<std::mutex> lock(t.mutex);
  for (size_t i = static_cast<size_t>(std::max(0L, from)); i < t.entries.size(); ++i) {
    const auto& e = t.entries[i];
    if (e.what == what && (robot.empty() || e.robot == robot) && (primitive.empty() || e.primitive == primitive) &&
        e.text.find(part) != std::string::npos)
      return static_cast<long>(i);
  }
  return -1;
}

// The result code of the driver goal at `goal` (-1 while none arrived).
int result_of(testing::Timeline& t, long goal) {
  std::lock_guard<std::mutex> lock(t.mutex);
  const std::string id = t.entries[static_cast<size_t>(goal)].goal_id;
  for (const auto& e : t.entries)
    if (e.what == "result" && e.goal_id == id) return e.code;
  return -1;
}

// Distinct drop_off goals that ended OK for a survivor ("target=survivor_2"); a goal
// request sent again (same id) counts once.
int delivered(testing::Timeline& t, const std::string& survivor) {
  std::set<std::string> ids;
  for (long i = find_text(t, "goal", "quadruped", "drop_off", "target=" + survivor); i >= 0;
       i = find_text(t, "goal", "quadruped", "drop_off", "target=" + survivor, i + 1)) {
    if (result_of(t, i) != kOk) continue;
    std::lock_guard<std::mutex> lock(t.mutex);
    ids.insert(t.entries[static_cast<size_t>(i)].goal_id);
  }
  return static_cast<int>(ids.size());
}

// Where the first relevant "found <survivor>" event is; -1 if none.
long found(testing::Timeline& t, const std::string& survivor) {
  std::lock_guard<std::mutex> lock(t.mutex);
  for (size_t i = 0; i < t.entries.size(); ++i) {
    const auto& e = t.entries[i];
    if (e.what == "event" && e.robot == "drone" && e.code == 1 && e.text.rfind("found " + survivor + " at", 0) == 0)
      return static_cast<long>(i);
  }
  return -1;
}

TEST(DisasterRelief, TheDroneFindsTheSurvivorsAndTheQuadrupedServesThemInTheOrderFound) {
  testing::DemoRun demo("disaster-relief");
  ASSERT_EQ(demo.run({"--scenario", "disaster_relief"}), 0) << demo.explain();
  testing::Timeline& t = demo.timeline;
  const long search = t.find("goal", "drone", "search");
  ASSERT_GE(search, 0) << demo.explain();
  EXPECT_GE(t.find("result", "drone", "search", search, kOk), 0) << demo.explain();
  long previous_event = search;
  long previous_delivery = search;
  for (const std::string& survivor : kSurvivors) {
    const long event = found(t, survivor);
    ASSERT_GT(event, previous_event) << survivor << " is found after the search started, in order\n" << demo.explain();
    const long delivery = find_text(t, "goal", "quadruped", "drop_off", "target=" + survivor);
    ASSERT_GT(delivery, event) << "no delivery before the survivor is found\n" << demo.explain();
    EXPECT_GT(delivery, previous_delivery) << survivor << " is served in the order found\n" << demo.explain();
    EXPECT_EQ(delivered(t, survivor), 1) << survivor << " gets one kit\n" << demo.explain();
    EXPECT_EQ(demo.goal_state_of("to " + survivor), TASK_COMPLETED) << demo.explain();
    previous_event = event;
    previous_delivery = delivery;
  }
  EXPECT_LT(t.find("cancel", "quadruped", ""), 0) << "nothing interrupts the quadruped\n" << demo.explain();
  EXPECT_EQ(demo.goal_state_of("search the rubble_field"), TASK_COMPLETED) << demo.explain();
  for (const auto& [key, ids] : demo.assignment_ids) EXPECT_EQ(ids.size(), 1u) << key;
}

TEST(DisasterRelief, TheSurvivorThePersonNamesIsServedFirstThenTheInterruptedDeliveryResumes) {
  testing::DemoRun demo("disaster-relief-reprioritise");
  ASSERT_EQ(demo.run({"--scenario", "disaster_relief", "--variant", "reprioritise"}), 0) << demo.explain();
  testing::Timeline& t = demo.timeline;
  const long first = find_text(t, "goal", "quadruped", "drop_off", "target=survivor_1");
  ASSERT_GE(first, 0) << demo.explain();
  const long stop = t.find("assignment", "quadruped", "stop", first);
  ASSERT_GE(stop, 0) << "the quadruped is stopped on its way to survivor_1\n" << demo.explain();
  EXPECT_EQ(result_of(t, first), static_cast<int>(DRIVER_CANCELLED)) << demo.explain();
  EXPECT_GE(found(t, "survivor_2"), 0) << demo.explain();
  EXPECT_LT(found(t, "survivor_3"), stop) << "the person spoke of a survivor the drone had found\n" << demo.explain();
  const long third = find_text(t, "goal", "quadruped", "drop_off", "target=survivor_3", stop);
  ASSERT_GT(third, stop) << demo.explain();
  EXPECT_EQ(result_of(t, third), kOk) << demo.explain();
  const long resumed = find_text(t, "goal", "quadruped", "drop_off", "target=survivor_1", third);
  ASSERT_GT(resumed, third) << "then the interrupted delivery\n" << demo.explain();
  EXPECT_NE(t.entries[static_cast<size_t>(resumed)].text.find("resume"), std::string::npos) << "resumed, not restarted\n"
                                                                                           << demo.explain();
  EXPECT_EQ(result_of(t, resumed), kOk) << demo.explain();
  const long second = find_text(t, "goal", "quadruped", "drop_off", "target=survivor_2");
  EXPECT_GT(second, resumed) << "survivor_2 waits for both\n" << demo.explain();
  for (const std::string& survivor : kSurvivors) {
    EXPECT_EQ(delivered(t, survivor), 1) << survivor << " gets one kit\n" << demo.explain();
    EXPECT_EQ(demo.goal_state_of("to " + survivor), TASK_COMPLETED) << demo.explain();
  }
}

}  // namespace
}  // namespace comuros
