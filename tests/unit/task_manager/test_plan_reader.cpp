#include <gtest/gtest.h>

#include "comuros/task_manager/plan_reader.h"

namespace comuros::task_manager {
namespace {

PlanCheckInput hardware() {
  PlanCheckInput input;
  input.robots = {"robot_dog", "waffle", "burger"};
  input.existing_goals = {"g1"};
  input.existing_steps = {"t1"};
  return input;
}

bool mentions(const ReadPlan& read, const std::string& text) {
  for (const auto& problem : read.problems) {
    if (problem.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(PlanReader, ReadsAValidPlanWithProseAroundIt) {
  const std::string output = R"(Here is the plan:
  {"goals": [{"id": "new1", "text": "waffle go to the bottle", "classification": "independent", "reason": "", "steps": ["s1"]}],
   "steps": [{"id": "s1", "kind": "task", "assignees": ["waffle"], "task": "go to bottle", "depends_on": [], "resumes": "", "goal": "new1"}],
   "message": "waffle goes"} Thanks!)";
  const ReadPlan read = read_plan(output, hardware());
  EXPECT_TRUE(read.problems.empty()) << read.problems.front();
  ASSERT_EQ(read.plan.steps.size(), 1u);
  EXPECT_EQ(read.plan.steps[0].assignees[0], "waffle");
}

TEST(PlanReader, GoalsAndStepsThatAreNotObjectsAreProblemsNotExceptions) {
  // Found by the plan_validator fuzz target: value() on a list entry that is a string threw.
  const std::string output =
      R"({"goals": ["g", {"id": "g2", "text": "t", "classification": "independent", "steps": ["s1"]}],
          "steps": [["x"], {"id": "s1", "kind": "task", "assignees": ["waffle"], "task": "go", "goal": "g2",
                            "depends_on": []}], "message": "m"})";
  const ReadPlan read = read_plan(output, hardware());
  std::string all;
  for (const auto& p : read.problems) all += p + "\n";
  EXPECT_NE(all.find("goals[0] must be an object"), std::string::npos) << all;
  EXPECT_NE(all.find("steps[0] must be an object"), std::string::npos) << all;
  ASSERT_EQ(read.plan.steps.size(), 1u);
  EXPECT_EQ(read.plan.steps[0].id, "s1");
}

TEST(PlanReader, RejectsUnknownRobotAndSubstringNames) {
  const std::string output = R"({"goals": [{"id": "new1", "text": "x", "classification": "independent", "reason": "", "steps": ["s1", "s2"]}],
   "steps": [{"id": "s1", "assignees": ["drone"], "task": "fly"}, {"id": "s2", "assignees": ["Waffle"], "task": "go"}], "message": ""})";
  const ReadPlan read = read_plan(output, hardware());
  EXPECT_TRUE(mentions(read, "'drone' is not a robot"));
  EXPECT_TRUE(mentions(read, "'Waffle' is not a robot"));
}

TEST(PlanReader, RejectsCyclesAndUnknownDependencies) {
  const std::string output = R"({"goals": [{"id": "new1", "text": "x", "classification": "sequential", "reason": "", "steps": []}],
   "steps": [{"id": "s1", "assignees": ["waffle"], "task": "a", "depends_on": ["s2"]},
             {"id": "s2", "assignees": ["burger"], "task": "b", "depends_on": ["s1"]},
             {"id": "s3", "assignees": ["burger"], "task": "c", "depends_on": ["s9"]}], "message": ""})";
  const ReadPlan read = read_plan(output, hardware());
  EXPECT_TRUE(mentions(read, "cycle"));
  EXPECT_TRUE(mentions(read, "unknown step 's9'"));
}

TEST(PlanReader, ChecksStopHumanAndInfeasibleForms) {
  const std::string output = R"({"goals": [{"id": "new1", "text": "x", "classification": "infeasible", "reason": "", "steps": []},
                                           {"id": "new2", "text": "y", "classification": "maybe", "reason": "", "steps": []}],
   "steps": [{"id": "s1", "kind": "stop", "assignees": ["waffle", "burger"], "task": ""},
             {"id": "s2", "kind": "human", "assignees": ["waffle"], "task": "put ball in box"},
             {"id": "s3", "kind": "task", "assignees": ["waffle"], "task": "go", "resumes": "g7"}], "message": ""})";
  const ReadPlan read = read_plan(output, hardware());
  EXPECT_TRUE(mentions(read, "gives no reason"));
  EXPECT_TRUE(mentions(read, "'maybe'"));
  EXPECT_TRUE(mentions(read, "a stop step names one robot"));
  EXPECT_TRUE(mentions(read, "assignee must be 'human'"));
  EXPECT_TRUE(mentions(read, "resumes 'g7'"));
}

TEST(PlanReader, NotJsonIsOneClearProblem) {
  const ReadPlan read = read_plan("Plan:\n1. Quadruped: STOP", hardware());
  ASSERT_EQ(read.problems.size(), 1u);
  EXPECT_TRUE(mentions(read, "not valid JSON"));
}

TEST(PlanReader, DuplicateStepIdsAreRejected) {
  const std::string output = R"({"goals": [], "steps": [{"id": "s1", "assignees": ["waffle"], "task": "a"},
                                                       {"id": "s1", "assignees": ["burger"], "task": "b"},
                                                       {"id": "t1", "assignees": ["burger"], "task": "c"}], "message": ""})";
  const ReadPlan read = read_plan(output, hardware());
  EXPECT_TRUE(mentions(read, "'s1' is not unique"));
  EXPECT_TRUE(mentions(read, "'t1' is not unique"));
}

TEST(PlanReader, SchemaRequiresTheFieldsTheReaderUses) {
  const auto& schema = plan_schema();
  EXPECT_EQ(schema["required"].size(), 4u);  // goals, steps, cancel_goals, message
  EXPECT_EQ(schema["properties"]["steps"]["items"]["properties"]["kind"]["enum"].size(), 3u);
}

}  // namespace
}  // namespace comuros::task_manager
