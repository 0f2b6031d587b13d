// The verifier rejects each planted defect and accepts the canonical recovery.
#include <gtest/gtest.h>

#include "comuros/task_manager/plan_verifier.h"
#include "test_support.h"

namespace comuros::task_manager {
namespace {

using testing::joined;
using testing::mentions;
using testing::task;

ProposedPlan plan_of(std::vector<ProposedStep> steps, const std::string& classification = "sequential") {
  ProposedPlan plan;
  plan.goals.push_back({"new1", "get the green object", classification, "", {}});
  for (const auto& s : steps) plan.goals[0].steps.push_back(s.id);
  plan.steps = std::move(steps);
  return plan;
}

// The green object lies on the floor next to waffle; the dog stands at (1, 0).
nlohmann::json fallen_context() {
  nlohmann::json context = testing::start_context();
  for (auto& object : context["objects"]) {
    if (object["name"] == "green_object") {
      object["on"] = "floor";
      object["position"] = {2.0, 0.5};
    }
  }
  for (auto& robot : context["robots"]) {
    if (robot["name"] == "robot_dog") robot["state"]["pose"] = {1.0, 0.0, 0.0};
  }
  return context;
}

TEST(PlanVerifier, AcceptsTheCanonicalRecovery) {
  const auto plan = plan_of({task("s1", "robot_dog", "sit"), task("s2", "waffle", "go to green_object, then pick green_object"),
                             task("s3", "waffle", "go to robot_dog, then place green_object on robot_dog", {"s1", "s2"}),
                             task("s4", "robot_dog", "stand", {"s3"}),
                             task("s5", "robot_dog", "carry green_object to (4,0)", {"s4"})});
  const Verification v = verify_plan(plan, fallen_context(), "");
  EXPECT_TRUE(v.ok()) << joined(v.errors);
  EXPECT_TRUE(v.warnings.empty()) << joined(v.warnings);
}

TEST(PlanVerifier, MissingSitBeforePlaceIsRejectedWithTheReachReason) {
  const auto plan = plan_of({task("s1", "waffle", "go to green_object, then pick green_object"),
                             task("s2", "waffle", "go to robot_dog, then place green_object on robot_dog", {"s1"})});
  const Verification v = verify_plan(plan, fallen_context(), "");
  ASSERT_FALSE(v.ok());
  EXPECT_TRUE(mentions(v.errors, "robot_dog must be sitting")) << joined(v.errors);
  EXPECT_TRUE(mentions(v.errors, "arm reaches 0.3 m high")) << joined(v.errors);
  EXPECT_TRUE(mentions(v.errors, "add a 'sit' step for robot_dog")) << joined(v.errors);
}

TEST(PlanVerifier, ArmThatCannotReachTheObjectIsRejected) {
  const auto plan = plan_of({task("s1", "waffle", "pick green_object")});  // waffle is not next to it
  const Verification v = verify_plan(plan, fallen_context(), "");
  ASSERT_FALSE(v.ok());
  EXPECT_TRUE(mentions(v.errors, "waffle is not at green_object (its arm reaches only 0.4 m)")) << joined(v.errors);
}

TEST(PlanVerifier, PayloadExceededIsRejected) {
  nlohmann::json context = fallen_context();
  for (auto& object : context["objects"]) {
    if (object["name"] == "green_object") object["mass_kg"] = 2.0;
  }
  const auto plan = plan_of({task("s1", "waffle", "go to green_object, then pick green_object")});
  const Verification v = verify_plan(plan, context, "");
  ASSERT_FALSE(v.ok());
  EXPECT_TRUE(mentions(v.errors, "green_object weighs 2 kg, more than waffle's payload of 0.5 kg")) << joined(v.errors);
}

TEST(PlanVerifier, MissingCapabilityIsRejected) {
  const auto plan = plan_of({task("s1", "burger", "go to green_object, then pick green_object")});
  const Verification v = verify_plan(plan, fallen_context(), "");
  ASSERT_FALSE(v.ok());
  EXPECT_TRUE(mentions(v.errors, "burger has no primitive for 'pick green_object'")) << joined(v.errors);
}

TEST(PlanVerifier, CompletedTaskRedoneIsRejectedUnlessAsked) {
  Mission mission;
  ProposedPlan first;
  first.goals.push_back({"new1", "waffle go to the bottle", "independent", "", {"s1"}});
  first.steps.push_back(task("s1", "waffle", "go to bottle"));
  mission.apply(first, "c1", false);
  mission.mark_dispatched("t1");
  mission.on_status("t1", "waffle", TASK_COMPLETED, "");
  const nlohmann::json context = testing::start_context(mission);
  ProposedPlan again;
  again.steps.push_back(task("s1", "waffle", "go to the bottle", {}, "g1"));
  const Verification replan = verify_plan(again, context, "");
  ASSERT_FALSE(replan.ok());
  EXPECT_TRUE(mentions(replan.errors, "already COMPLETED")) << joined(replan.errors);
  EXPECT_TRUE(mentions(replan.errors, "redoes completed step t1")) << joined(replan.errors);
  // Asked for: "repeat the earlier task" makes it a new goal the user wants.
  ProposedPlan repeat;
  repeat.goals.push_back({"new1", "waffle go to the bottle", "independent", "", {"s1"}});
  repeat.steps.push_back(task("s1", "waffle", "go to bottle"));
  EXPECT_FALSE(mentions(verify_plan(repeat, context, "repeat the earlier task").errors, "redoes"));
}

// Found by `comuros soak` (docs/reliability.md, "Soak"): the rounds ask for the same carry
// every other time; a replan of a later round's goal (its robot lost and back) that resumed
// the carry was rejected as redoing round 1's completed step, and the goal was left stranded.
TEST(PlanVerifier, AGoalAskedForAgainMayRedoTheStepsOfTheFinishedOneWhenReplanned) {
  const std::string carry = "robot_dog carry the green object on your back to (4, 0)";
  Mission mission;
  ProposedPlan round1;
  round1.goals.push_back({"new1", carry, "independent", "", {"s1"}});
  round1.steps.push_back(task("s1", "robot_dog", "resume carry green_object to (4,0)"));
  mission.apply(round1, "c1", false);
  mission.mark_dispatched("t1");
  mission.on_status("t1", "robot_dog", TASK_COMPLETED, "");
  ProposedPlan later;  // the same request again, and another goal
  later.goals.push_back({"new1", carry, "independent", "", {"s1"}});
  later.goals.push_back({"new2", "waffle go to the bottle", "independent", "", {"s2"}});
  later.steps.push_back(task("s1", "robot_dog", "carry green_object to (4,0)"));
  later.steps.push_back(task("s2", "waffle", "go to bottle"));
  mission.apply(later, "c2", false);
  mission.mark_dispatched("t2");
  mission.mark_dispatched("t3");
  mission.on_status("t2", "robot_dog", TASK_FAILED, "robot robot_dog is lost");
  const nlohmann::json context = testing::start_context(mission);
  ProposedPlan replan;
  replan.goals.push_back({"g2", carry, "independent", "", {"s1"}});
  replan.steps.push_back(task("s1", "robot_dog", "resume carry green_object to (4,0)", {}, "g2"));
  replan.steps.back().resumes = "g2";
  const Verification same = verify_plan(replan, context, "");
  EXPECT_FALSE(mentions(same.errors, "redoes")) << joined(same.errors);
  // Another goal's request does not make that work wanted again.
  ProposedPlan other;
  other.steps.push_back(task("s1", "robot_dog", "resume carry green_object to (4,0)", {}, "g3"));
  EXPECT_TRUE(mentions(verify_plan(other, context, "").errors, "redoes completed step t1"))
      << joined(verify_plan(other, context, "").errors);
}

TEST(PlanVerifier, TeamAndHumanStepsMustBeWellFormed) {
  ProposedStep team = task("s1", "waffle", "carry the box together");
  team.assignees = {"waffle", "waffle"};
  ProposedStep human = task("s2", "waffle", "put the ball in the box");
  human.kind = STEP_HUMAN;
  const Verification v = verify_plan(plan_of({team, human}, "coordinated"), fallen_context(), "");
  EXPECT_TRUE(mentions(v.errors, "names a team member twice")) << joined(v.errors);
  EXPECT_TRUE(mentions(v.errors, "a human step has exactly one assignee, 'human'")) << joined(v.errors);
}

TEST(PlanVerifier, FreeFormTextIsAWarningNotAnError) {
  const auto plan = plan_of({task("s1", "waffle", "wave hello to everybody in the room")});
  const Verification v = verify_plan(plan, fallen_context(), "");
  EXPECT_TRUE(v.ok()) << joined(v.errors);
  EXPECT_TRUE(mentions(v.warnings, "cannot be checked")) << joined(v.warnings);
}

TEST(PlanVerifier, LostRobotIsRejected) {
  nlohmann::json context = fallen_context();
  for (auto& robot : context["robots"]) {
    if (robot["name"] == "waffle") robot["state"]["available"] = false;
  }
  const Verification v = verify_plan(plan_of({task("s1", "waffle", "go to bottle")}), context, "");
  EXPECT_TRUE(mentions(v.errors, "waffle is not available")) << joined(v.errors);
}

}  // namespace
}  // namespace comuros::task_manager
