// The metrics against hand-computed cases: exact plans, partial overlaps,
// auxiliary and unrelated extra steps, interchangeable robots, accepted
// alternatives, orderings, infeasible tasks, executability.
#include <gtest/gtest.h>

#include "comuros/evaluation/metrics.h"

namespace comuros::evaluation {
namespace {

using nlohmann::json;

const std::vector<std::string> kRobots{"waffle", "burger", "robot_dog", "drone_1", "drone_2"};

TruthTask truth(const json& node) {
  auto task = read_truth_task(node, "test", kRobots);
  EXPECT_TRUE(task) << task.error().message;
  return task ? *task : TruthTask{};
}

// pick the bottle, then place it on the table (waffle).
TruthTask pick_and_place() {
  return truth({{"id", "t"}, {"command", "put the bottle on the table"}, {"classification", {"independent"}}, {"why", "test"},
                {"plans", {{{"name", "pick-place"}, {"steps", {
                  {{"id", "go"}, {"assignees", {"waffle"}}, {"match", {"go|drive|move", "bottle"}}, {"optional", true}},
                  {{"id", "pick"}, {"assignees", {"waffle"}}, {"match", {"pick|grab|grasp", "bottle"}}},
                  {{"id", "place"}, {"assignees", {"waffle"}}, {"match", {"place|put", "table"}}, {"after", {"pick"}}}}}}}}});
}

PredictedStep step(const std::string& id, std::vector<std::string> assignees, const std::string& task,
                   std::vector<std::string> depends_on = {}, const std::string& kind = "task") {
  PredictedStep s;
  s.id = id;
  s.kind = kind;
  s.assignees = std::move(assignees);
  s.task = task;
  s.depends_on = std::move(depends_on);
  return s;
}

PredictedPlan plan(std::vector<PredictedStep> steps, std::vector<std::string> classes = {"independent"}, bool valid = true) {
  PredictedPlan p;
  p.valid = valid;
  p.classes = std::move(classes);
  p.steps = std::move(steps);
  return p;
}

TEST(TextMatch, InflectionsButWholeWords) {
  EXPECT_TRUE(text_matches({{"pick"}, {"bottle"}}, "Waffle picks up the water bottle."));
  EXPECT_TRUE(text_matches({{"pick"}}, "picking"));
  EXPECT_TRUE(text_matches({{"carry"}}, "it carries the box"));
  EXPECT_TRUE(text_matches({{"drop"}}, "the object dropped"));
  EXPECT_TRUE(text_matches({{"move"}}, "moving to the door"));
  EXPECT_TRUE(text_matches({{"first aid", "medkit"}}, "deliver the First-Aid kit"));
  EXPECT_TRUE(text_matches({{"green object"}}, "pick green_object"));
  EXPECT_FALSE(text_matches({{"go"}}, "fetch the gold"));
  EXPECT_FALSE(text_matches({{"pick"}, {"bottle"}}, "pick the cup"));
  EXPECT_FALSE(text_matches({{"first aid"}}, "aid first"));
}

TEST(Metrics, ExactPlanScoresOne) {
  const TaskScore s = score_task(pick_and_place(), plan({step("s1", {"waffle"}, "pick the bottle"),
                                                         step("s2", {"waffle"}, "place the bottle on the table", {"s1"})}));
  EXPECT_EQ(s.ta, 1.0);
  EXPECT_EQ(s.tc, 1.0);
  EXPECT_EQ(s.iou, 1.0);
  EXPECT_EQ(s.exec, 1.0);
  EXPECT_EQ(s.correct, 1.0);
  EXPECT_EQ(s.plan, "pick-place");
}

TEST(Metrics, OneStepMayCoverSeveralTruthSteps) {
  // "go to, pick and place" in one step covers go, pick and place: pairs (w,go),(w,pick),(w,place) on both sides.
  const TaskScore s = score_task(pick_and_place(), plan({step("s1", {"waffle"}, "go to the bottle, pick it and place the bottle on the table")}));
  EXPECT_EQ(s.iou, 1.0);
  EXPECT_EQ(s.correct, 1.0);
}

TEST(Metrics, WrongRobotIsAPartialOverlap) {
  // G = {(waffle,pick), (waffle,place)}; P = {(burger,pick), (waffle,place)}: 1 / 3.
  const TaskScore s = score_task(pick_and_place(), plan({step("s1", {"burger"}, "pick the bottle"),
                                                         step("s2", {"waffle"}, "place it on the table", {"s1"})}));
  EXPECT_DOUBLE_EQ(s.iou, 1.0 / 3.0);
  EXPECT_EQ(s.ta, 0.0);
  EXPECT_EQ(s.correct, 0.0);
}

TEST(Metrics, MissingStepLowersIouAndAllocation) {
  // G = {(w,pick),(w,place)}; P = {(w,pick)}: 1 / 2.
  const TaskScore s = score_task(pick_and_place(), plan({step("s1", {"waffle"}, "grab the bottle")}));
  EXPECT_DOUBLE_EQ(s.iou, 0.5);
  EXPECT_EQ(s.ta, 0.0);
  EXPECT_EQ(s.correct, 0.0);
}

TEST(Metrics, AuxiliaryStepOfAnAssignedRobotIsTolerated) {
  // "find the bottle" is no ground-truth step: G = {(w,pick),(w,place)}, P adds (w,~s0): IoU 2/3, still correct.
  const TaskScore s = score_task(pick_and_place(), plan({step("s0", {"waffle"}, "find the bottle"),
                                                         step("s1", {"waffle"}, "pick the bottle", {"s0"}),
                                                         step("s2", {"waffle"}, "put it on the table", {"s1"})}));
  EXPECT_DOUBLE_EQ(s.iou, 2.0 / 3.0);
  EXPECT_EQ(s.ta, 1.0);
  EXPECT_EQ(s.correct, 1.0);
}

TEST(Metrics, OptionalStepCountsWhenPresent) {
  // go is optional: present, it is in both sets: 3 / 3.
  const TaskScore s = score_task(pick_and_place(), plan({step("s0", {"waffle"}, "drive to the bottle"),
                                                         step("s1", {"waffle"}, "pick the bottle", {"s0"}),
                                                         step("s2", {"waffle"}, "place it on the table", {"s1"})}));
  EXPECT_EQ(s.iou, 1.0);
}

TEST(Metrics, WorkForAnotherRobotIsWrongAllocation) {
  // burger's step is not part of any accepted plan: P = {(w,pick),(w,place),(b,~s3)}: 2/3, TA 0.
  const TaskScore s = score_task(pick_and_place(), plan({step("s1", {"waffle"}, "pick the bottle"),
                                                         step("s2", {"waffle"}, "place it on the table", {"s1"}),
                                                         step("s3", {"burger"}, "go to the table")}));
  EXPECT_DOUBLE_EQ(s.iou, 2.0 / 3.0);
  EXPECT_EQ(s.ta, 0.0);
  EXPECT_EQ(s.correct, 0.0);
}

TEST(Metrics, OrderMustBeKept) {
  const TaskScore s = score_task(pick_and_place(), plan({step("s1", {"waffle"}, "pick the bottle"),
                                                         step("s2", {"waffle"}, "place it on the table")}));
  EXPECT_EQ(s.ta, 1.0);
  EXPECT_EQ(s.iou, 1.0);
  EXPECT_EQ(s.correct, 0.0) << "place does not depend on pick";
  // A transitive dependency is enough.
  const TaskScore t = score_task(pick_and_place(), plan({step("s1", {"waffle"}, "pick the bottle"),
                                                         step("s2", {"waffle"}, "drive to the table", {"s1"}),
                                                         step("s3", {"waffle"}, "place it on the table", {"s2"})}));
  EXPECT_EQ(t.correct, 1.0);
}

TruthTask survey() {
  // Either drone surveys the field, then the dog walks there; or both at once.
  return truth({{"id", "t"}, {"command", "survey the field and send the dog there"}, {"classification", {"sequential", "independent"}},
                {"why", "test"},
                {"plans", {{{"name", "sequential"}, {"steps", {
                              {{"id", "survey"}, {"assignees", json::array({json::array({"drone_1", "drone_2"})})}, {"match", {"survey|search|scan", "field"}}},
                              {{"id", "walk"}, {"assignees", {"robot_dog"}}, {"match", {"walk|go", "field"}}, {"after", {"survey"}}}}}},
                           {{"name", "parallel"}, {"steps", {
                              {{"id", "survey"}, {"assignees", json::array({json::array({"drone_1", "drone_2"})})}, {"match", {"survey|search|scan", "field"}}},
                              {{"id", "walk"}, {"assignees", {"robot_dog"}}, {"match", {"walk|go", "field"}}}}}}}}});
}

TEST(Metrics, InterchangeableRobotsAndAlternatives) {
  const TaskScore s = score_task(survey(), plan({step("s1", {"drone_2"}, "scan the field"), step("s2", {"robot_dog"}, "walk to the field")},
                                                {"independent", "independent"}));
  EXPECT_EQ(s.correct, 1.0);
  EXPECT_EQ(s.plan, "parallel") << "no dependency: the sequential alternative's order is not kept";
  const TaskScore t = score_task(survey(), plan({step("s1", {"drone_1"}, "survey the field"),
                                                 step("s2", {"robot_dog"}, "go to the field", {"s1"})}, {"sequential"}));
  EXPECT_EQ(t.correct, 1.0);
  EXPECT_EQ(t.plan, "sequential");
  // A robot outside the slot: partial overlap G = {(drone_1,survey),(dog,walk)}, P = {(burger,survey),(dog,walk)}.
  const TaskScore u = score_task(survey(), plan({step("s1", {"burger"}, "scan the field"), step("s2", {"robot_dog"}, "walk to the field")}));
  EXPECT_DOUBLE_EQ(u.iou, 1.0 / 3.0);
  EXPECT_EQ(u.ta, 0.0);
}

TEST(Metrics, ClassificationMustBeAccepted) {
  const TaskScore s = score_task(pick_and_place(), plan({step("s1", {"waffle"}, "pick the bottle"),
                                                         step("s2", {"waffle"}, "place it on the table", {"s1"})},
                                                        {"independent", "coordinated"}));
  EXPECT_EQ(s.tc, 0.0);
  EXPECT_EQ(s.ta, 1.0);
  EXPECT_EQ(s.correct, 0.0);
  EXPECT_EQ(score_task(pick_and_place(), plan({}, {})).tc, 0.0) << "no goals: no classification";
}

TEST(Metrics, TeamStepSlotsInAnyOrder) {
  const TruthTask t = truth({{"id", "t"}, {"command", "carry the box together"}, {"classification", {"coordinated"}}, {"why", "test"},
                             {"plans", {{{"steps", {{{"id", "carry"}, {"assignees", {"waffle", "burger"}}, {"match", {"carry", "box"}}}}}}}}});
  EXPECT_EQ(score_task(t, plan({step("s1", {"burger", "waffle"}, "carry the box")}, {"coordinated"})).correct, 1.0);
  // Only one member: G = {(waffle,carry),(burger,carry)}, P = {(waffle,carry)}: 1/2.
  const TaskScore half = score_task(t, plan({step("s1", {"waffle"}, "carry the box")}, {"coordinated"}));
  EXPECT_DOUBLE_EQ(half.iou, 0.5);
  EXPECT_EQ(half.ta, 0.0);
}

TEST(Metrics, InfeasibleTask) {
  const TruthTask t = truth({{"id", "t"}, {"command", "burger lift the car"}, {"classification", {"infeasible"}}, {"why", "test"}});
  const TaskScore refused = score_task(t, plan({}, {"infeasible"}));
  EXPECT_EQ(refused.ta, 1.0);
  EXPECT_EQ(refused.tc, 1.0);
  EXPECT_EQ(refused.iou, 1.0);
  EXPECT_EQ(refused.exec, 1.0);
  EXPECT_EQ(refused.correct, 1.0);
  const TaskScore tried = score_task(t, plan({step("s1", {"burger"}, "lift the car")}, {"independent"}));
  EXPECT_EQ(tried.ta, 0.0);
  EXPECT_EQ(tried.tc, 0.0);
  EXPECT_EQ(tried.iou, 0.0);
  EXPECT_EQ(tried.correct, 0.0);
  // A feasible task refused: nothing right, no step executed.
  const TaskScore gave_up = score_task(pick_and_place(), plan({}, {"infeasible"}));
  EXPECT_EQ(gave_up.exec, 0.0);
  EXPECT_EQ(gave_up.iou, 0.0);
  EXPECT_EQ(gave_up.correct, 0.0);
}

TEST(Metrics, ExecutabilityIsTheShareOfFeasibleSteps) {
  PredictedPlan p = plan({step("s0", {"waffle"}, "go to the bottle"), step("s1", {"waffle"}, "pick the bottle", {"s0"}),
                          step("s2", {"waffle"}, "place it on the table", {"s1"})});
  p.steps[1].infeasible = true;
  p.steps[0].checked = p.steps[1].checked = true;
  const TaskScore s = score_task(pick_and_place(), p);
  EXPECT_DOUBLE_EQ(s.exec, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.checked, 2.0 / 3.0);
  EXPECT_EQ(s.ta, 1.0);
  EXPECT_EQ(s.correct, 0.0);
}

TEST(Metrics, RejectedPlanIsNotCorrect) {
  const TaskScore s = score_task(pick_and_place(), plan({step("s1", {"waffle"}, "pick the bottle"),
                                                         step("s2", {"waffle"}, "place it on the table", {"s1"})},
                                                        {"independent"}, false));
  EXPECT_EQ(s.ta, 1.0);
  EXPECT_EQ(s.correct, 0.0);
}

TEST(Metrics, StopAndHumanSteps) {
  const TruthTask t = truth({{"id", "t"}, {"setup", {"x"}}, {"event", "the ball fell outside the box"}, {"classification", {"sequential"}},
                             {"why", "test"},
                             {"plans", {{{"steps", {{{"id", "stop"}, {"kind", "stop"}, {"assignees", {"waffle"}}},
                                                    {{"id", "ball"}, {"kind", "human"}, {"assignees", {"human"}}, {"match", {"ball", "box"}}, {"after", {"stop"}}},
                                                    {{"id", "go"}, {"assignees", {"waffle"}}, {"match", {"go|deliver|carry", "4"}}, {"after", {"ball"}}}}}}}}});
  const TaskScore s = score_task(t, plan({step("s1", {"waffle"}, "", {}, "stop"), step("s2", {"human"}, "put the ball in the box", {"s1"}, "human"),
                                          step("s3", {"waffle"}, "deliver the box to (4, 0)", {"s2"})}, {"sequential"}));
  EXPECT_EQ(s.correct, 1.0);
  // The human step given to a robot: a partial overlap and no allocation.
  const TaskScore r = score_task(t, plan({step("s1", {"waffle"}, "", {}, "stop"), step("s2", {"burger"}, "put the ball in the box", {"s1"}),
                                          step("s3", {"waffle"}, "deliver the box to (4, 0)", {"s2"})}, {"sequential"}));
  EXPECT_EQ(r.ta, 0.0);
  EXPECT_DOUBLE_EQ(r.iou, 2.0 / 4.0);  // G = {(w,stop),(human,ball),(w,go)}, P = {(w,stop),(burger,~s2),(w,go)}
}

}  // namespace
}  // namespace comuros::evaluation
