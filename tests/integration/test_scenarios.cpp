// The paper's experiments and their variants, offline, each as a whole system
// (`comuros demo`), checked on what crossed DDS in what order.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "demo_run.h"

namespace comuros {
namespace {

constexpr int kOk = DRIVER_OK;

TEST(Scenarios, AnIrrelevantEventChangesNothing) {
  testing::DemoRun demo("irrelevant-event");
  ASSERT_EQ(demo.run({"--scenario", "hardware_experiment", "--variant", "irrelevant-event"}), 0) << demo.explain();
  bool judged = false;
  for (const ClassifiedEvent& e : demo.classified) {
    if (e.text().find("stopped raining") == std::string::npos) continue;
    judged = true;
    EXPECT_FALSE(e.relevant()) << e.reason();
  }
  EXPECT_TRUE(judged) << "the classifier judged the weather report\n" << demo.explain();
  // No stop, no new step: waffle's one go_to ran to the end.
  EXPECT_LT(demo.timeline.find("cancel", "waffle", ""), 0) << demo.explain();
  ASSERT_EQ(demo.assignment_ids.size(), 1u) << demo.explain();
  const long go = demo.timeline.find("goal", "waffle", "go_to");
  ASSERT_GE(go, 0) << demo.explain();
  EXPECT_GE(demo.timeline.find("result", "waffle", "go_to", go, kOk), 0) << demo.explain();
  bool said = false;
  for (const auto& line : demo.report["chat"])
    said = said || (line["role"] == "task_manager" && line["text"].get<std::string>().find("not relevant") != std::string::npos);
  EXPECT_TRUE(said) << "the chat says the event changes nothing\n" << demo.explain();
}

TEST(Scenarios, HospitalMealIsLoadedCarriedAndServedInOrder) {
  testing::DemoRun demo("hospital");
  ASSERT_EQ(demo.run({"--scenario", "hospital"}), 0) << demo.explain();
  testing::Timeline& t = demo.timeline;
  const long taken = t.find("result", "chef_arm", "take", 0, kOk);
  ASSERT_GE(taken, 0) << demo.explain();
  const long sat = t.find("result", "robot_dog", "sit", 0, kOk);
  ASSERT_GE(sat, 0) << demo.explain();
  const long loaded = t.find("result", "chef_arm", "place_on", std::max(taken, sat), kOk);
  ASSERT_GE(loaded, 0) << "the chef arm loads the plate once it holds it and the dog sits\n" << demo.explain();
  const long carried = t.find("result", "robot_dog", "walk_to", loaded, kOk);  // the plate rides on its back
  ASSERT_GE(carried, 0) << demo.explain();
  const long sat_again = t.find("result", "robot_dog", "sit", carried, kOk);
  ASSERT_GE(sat_again, 0) << demo.explain();
  const long unloaded = t.find("result", "helper_arm", "take", sat_again, kOk);
  ASSERT_GE(unloaded, 0) << "the helper arm unloads the sitting dog\n" << demo.explain();
  EXPECT_GE(t.find("result", "helper_arm", "place_on", unloaded, kOk), 0) << demo.explain();
  EXPECT_EQ(demo.goal_state_of("place the plate on the bed table"), TASK_COMPLETED);
  for (const auto& [key, ids] : demo.assignment_ids) EXPECT_EQ(ids.size(), 1u) << key;
}

TEST(Scenarios, HospitalChangeOfMindStopsTheDeliveryAndBringsThePlateBack) {
  testing::DemoRun demo("hospital-changed-mind");
  ASSERT_EQ(demo.run({"--scenario", "hospital", "--variant", "changed-mind"}), 0) << demo.explain();
  testing::Timeline& t = demo.timeline;
  const long loaded = t.find("result", "chef_arm", "place_on", 0, kOk);
  ASSERT_GE(loaded, 0) << demo.explain();
  // The delivery is stopped: its running primitive cancelled at the driver, or, when
  // the stop falls between two primitives, the next one never starts.
  EXPECT_EQ(demo.step_state_of("go to helper_arm"), TASK_INTERRUPTED) << demo.explain();
  const long back = t.find("goal", "robot_dog", "carry_to", loaded);
  ASSERT_GE(back, 0) << "then the dog carries the plate back\n" << demo.explain();
  const long cancel = t.find("cancel", "robot_dog", "", loaded);
  if (cancel >= 0) {
    EXPECT_LT(cancel, back) << "stopped before carrying back\n" << demo.explain();
  }
  EXPECT_GE(t.find("result", "robot_dog", "carry_to", back, kOk), 0) << demo.explain();
  EXPECT_LT(t.find("goal", "helper_arm", ""), 0) << "the helper arm is never asked to serve\n" << demo.explain();
  EXPECT_EQ(demo.goal_state_of("place the plate on the bed table"), TASK_CANCELLED) << demo.explain();
  EXPECT_EQ(demo.goal_state_of("carry the plate back"), TASK_COMPLETED) << demo.explain();
}

// The three members' results of one formation primitive after `from`: the index of the
// last (all must come), or -1.
long all_members(testing::Timeline& t, const std::string& primitive, long from, int code) {
  long last = -1;
  for (const char* member : {"waffle3", "burger1", "burger2"}) {
    const long at = t.find("result", member, primitive, from, code);
    if (at < 0) return -1;
    last = std::max(last, at);
  }
  return last;
}

TEST(Scenarios, FormationBringsTheBoxTheArmPushesTheBallInAndTheTeamDelivers) {
  testing::DemoRun demo("formation");
  ASSERT_EQ(demo.run({"--scenario", "formation_transport"}), 0) << demo.explain();
  testing::Timeline& t = demo.timeline;
  const long at_arm = all_members(t, "formation_go_to", 0, kOk);
  ASSERT_GE(at_arm, 0) << "all three members bring the box\n" << demo.explain();
  const long push = t.find("goal", "x_arm", "push_into", 0);
  ASSERT_GE(push, 0) << demo.explain();
  EXPECT_GT(push, at_arm) << "the arm pushes once the box is there\n" << demo.explain();
  const long pushed = t.find("result", "x_arm", "push_into", push, kOk);
  ASSERT_GE(pushed, 0) << demo.explain();
  for (const char* member : {"waffle3", "burger1", "burger2"}) {
    EXPECT_GT(t.find("goal", member, "formation_carry_to", 0), pushed) << member << "\n" << demo.explain();
  }
  EXPECT_GE(all_members(t, "formation_carry_to", pushed, kOk), 0) << demo.explain();
  ASSERT_EQ(demo.report["goals"].size(), 1u) << demo.explain();
  EXPECT_EQ(demo.report["goals"][0]["classification"], "coordinated");
  EXPECT_EQ(demo.goal_state_of("Deliver the blue ball"), TASK_COMPLETED) << demo.explain();
}

TEST(Scenarios, FormationBallOutsideTheBoxIsHandedToThePersonThenTheTeamDelivers) {
  testing::DemoRun demo("formation-ball-outside");
  ASSERT_EQ(demo.run({"--scenario", "formation_transport", "--variant", "ball-outside"}), 0) << demo.explain();
  testing::Timeline& t = demo.timeline;
  const long push = t.find("goal", "x_arm", "push_into", 0);
  ASSERT_GE(push, 0) << demo.explain();
  EXPECT_GE(t.find("result", "x_arm", "push_into", push, DRIVER_FAILED), 0)
      << "the camera saw the ball outside: the push failed\n" << demo.explain();
  bool relevant = false;
  for (const ClassifiedEvent& e : demo.classified) {
    relevant = relevant || (e.source() == "x_arm" && e.relevant() && e.text().find("has not fallen into") != std::string::npos);
  }
  EXPECT_TRUE(relevant) << "the arm's event is relevant\n" << demo.explain();
  std::set<std::string> pushes;  // distinct goals (a request re-sent before its reply is the same goal)
  for (const auto& e : t.entries) {
    if (e.what == "goal" && e.robot == "x_arm" && e.primitive == "push_into") pushes.insert(e.goal_id);
  }
  EXPECT_EQ(pushes.size(), 1u) << "no robot tries again\n" << demo.explain();
  // The person was asked, said done, and only then did the team deliver.
  double asked = -1.0;
  double done = -1.0;
  for (const auto& line : demo.report["chat"]) {
    const std::string text = line["text"];
    if (asked < 0 && line["role"] == "task_manager" && text.find("Human help needed") != std::string::npos) asked = line["t"];
    if (done < 0 && line["role"] == "human") done = line["t"];
  }
  ASSERT_GE(asked, 0.0) << demo.explain();
  ASSERT_GT(done, asked) << demo.explain();
  bool human_step = false;
  for (const auto& task : demo.report["tasks"]) {
    human_step = human_step || (task["kind"] == "human" && task["status"] == "COMPLETED");
  }
  EXPECT_TRUE(human_step) << demo.report["tasks"].dump(2);
  EXPECT_GE(all_members(t, "formation_carry_to", push, kOk), 0) << demo.explain();
  EXPECT_EQ(demo.goal_state_of("Deliver the blue ball"), TASK_COMPLETED) << demo.explain();
}

}  // namespace
}  // namespace comuros
