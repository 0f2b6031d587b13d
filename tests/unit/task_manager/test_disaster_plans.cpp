// The disaster-relief scenario planned offline (builtin planner) through the
// task manager's own planning rounds: the survivors are unknown until the
// drone reports them, each report becomes a delivery in the order found, and
// the person can move one survivor to the front.
#include <gtest/gtest.h>

#include <algorithm>

#include "comuros/planning/builtin.h"
#include "comuros/scenario/scenario.h"
#include "comuros/task_manager/belief.h"
#include "comuros/task_manager/brain.h"
#include "comuros/task_manager/planning_input.h"
#include "comuros/task_manager/planning_session.h"

namespace comuros::task_manager {
namespace {

using nlohmann::json;

Expected<LlmReply> builtin(const LlmRequest& request) {
  LlmReply reply;
  auto plan = planning::builtin_plan(json::parse(request.context_json()));
  reply.ok(plan.has_value());
  if (plan) reply.content(plan->dump());
  else reply.error(plan.error().message);
  return reply;
}

struct Planned {
  PlanningRound round;
  std::vector<std::string> lines;  // "robot: task" in step order
};

std::string dump(const Planned& p) {
  std::string out = p.round.plan.message + "\n";
  for (const auto& l : p.lines) out += "  " + l + "\n";
  for (const auto& e : p.round.problems) out += "  problem: " + e + "\n";
  return out;
}

class DisasterPlans : public ::testing::Test {
 protected:
  DisasterPlans() : scenario_(load()), belief_(scenario_, true) {}

  static scenario::Scenario load() {
    auto loaded = scenario::load(std::string(COMUROS_SOURCE_DIR) + "/scenarios/disaster_relief");
    if (!loaded) throw std::runtime_error(loaded.error().message);
    return *loaded;
  }

  Planned round(const std::string& command, const json& events) {
    const Planner planner(scenario_, BrainOptions{});
    PlanningInput input = make_planning_input(scenario_, belief_, mission_, nullptr, command, events);
    Planned out{planner.run(input, mission_view(mission_), builtin), {}};
    for (const ProposedStep& s : out.round.plan.steps) {
      out.lines.push_back((s.assignees.empty() ? std::string("?") : s.assignees.front()) + ": " +
                          (s.kind == STEP_STOP ? std::string("STOP") : s.task));
    }
    return out;
  }

  // The drone reports a survivor (what the driver's camera watcher sends).
  Planned found(const std::string& survivor, double x, double y) {
    Observation o;
    o.object(survivor);
    o.relation("found");
    o.support("floor");
    o.has_position(true);
    o.x(x);
    o.y(y);
    belief_.on_observations({o});
    json event = {{"id", "found-" + survivor}, {"source", "drone"}, {"text", "found " + survivor},
                  {"observation", {{"object", survivor}, {"on", "floor"}, {"position", {x, y}}}}};
    return round("", json::array({event}));
  }

  // Applies a plan; the listed steps (by task text) start running.
  std::vector<std::string> apply(const Planned& p, bool replanning, const std::vector<std::string>& running = {}) {
    const auto ids = mission_.apply(p.round.plan, "round", replanning);
    for (const std::string& id : ids) {
      const Step* step = mission_.step(id);
      if (step->kind == STEP_STOP) {
        mission_.mark_dispatched(id);
        for (const auto& r : step->assignees) mission_.on_status(id, r, TASK_COMPLETED, "");
      }
    }
    for (const std::string& task : running) start(task);
    return ids;
  }

  const Step* step_with(const std::string& task) const {
    for (const Step& s : mission_.steps())
      if (s.task == task && (s.state == TASK_PENDING || s.state == TASK_IN_PROGRESS)) return &s;
    return nullptr;
  }
  void start(const std::string& task) {
    const Step* step = step_with(task);
    ASSERT_NE(step, nullptr) << task;
    mission_.mark_dispatched(step->id);
    mission_.on_status(step->id, step->assignees.front(), TASK_IN_PROGRESS, "");
  }
  void finish(const std::string& task) {
    const Step* step = step_with(task);
    ASSERT_NE(step, nullptr) << task;
    mission_.on_status(step->id, step->assignees.front(), TASK_COMPLETED, "");
  }
  void interrupt(const std::string& task) {
    const Step* step = step_with(task);
    ASSERT_NE(step, nullptr) << task;
    mission_.on_status(step->id, step->assignees.front(), TASK_INTERRUPTED, "stopped by task manager");
  }

  scenario::Scenario scenario_;
  Belief belief_;
  Mission mission_;
};

TEST_F(DisasterPlans, TheSearchComesFirstAndTheSurvivorsAreNotKnownYet) {
  const PlanningInput input = make_planning_input(scenario_, belief_, mission_, nullptr, "x", json::array());
  for (const auto& o : input.objects) EXPECT_EQ(o["name"].get<std::string>().rfind("survivor", 0), std::string::npos) << o.dump();
  Planned p = round("Search the rubble field for survivors and deliver first aid to each one", json::array());
  ASSERT_TRUE(p.round.valid()) << dump(p);
  ASSERT_EQ(p.round.plan.goals.size(), 1u) << dump(p);
  EXPECT_EQ(p.round.plan.goals[0].text, "drone search the rubble_field for survivors and quadruped give a first aid kit to each survivor");
  EXPECT_EQ(p.lines, std::vector<std::string>{"drone: search rubble_field"}) << dump(p);
}

TEST_F(DisasterPlans, EachSurvivorFoundGetsTheNextKitInTheOrderFound) {
  apply(round("Search the rubble field for survivors and deliver first aid to each one", json::array()), false,
        {"search rubble_field"});
  Planned first = found("survivor_1", 2.0, -3.0);
  ASSERT_TRUE(first.round.valid()) << dump(first);
  EXPECT_EQ(first.lines, std::vector<std::string>{"quadruped: give kit_1 to survivor_1"}) << dump(first);
  apply(first, true, {"give kit_1 to survivor_1"});

  // Found while the quadruped is on its way: it carries on, the new one waits.
  Planned second = found("survivor_2", 4.0, -1.0);
  ASSERT_TRUE(second.round.valid()) << dump(second);
  EXPECT_EQ(second.lines, std::vector<std::string>{"quadruped: give kit_2 to survivor_2"}) << dump(second);
  apply(second, true);

  Planned third = found("survivor_3", 1.5, 1.0);
  ASSERT_TRUE(third.round.valid()) << dump(third);
  const std::vector<std::string> in_order{"quadruped: give kit_2 to survivor_2", "quadruped: give kit_3 to survivor_3"};
  EXPECT_EQ(third.lines, in_order) << dump(third);
  ASSERT_EQ(third.round.plan.steps.size(), 2u);
  EXPECT_EQ(third.round.plan.steps[1].depends_on, std::vector<std::string>{third.round.plan.steps[0].id}) << dump(third);

  // A completed delivery is never redone.
  apply(third, true);
  finish("give kit_1 to survivor_1");
  Planned fourth = found("survivor_4", 3.0, 3.0);
  ASSERT_TRUE(fourth.round.valid()) << dump(fourth);
  for (const auto& line : fourth.lines) EXPECT_EQ(line.find("survivor_1"), std::string::npos) << dump(fourth);
  EXPECT_EQ(fourth.lines.back(), "quadruped: give kit_4 to survivor_4") << dump(fourth);
}

TEST_F(DisasterPlans, TheSurvivorThePersonNamesIsServedFirstThenTheInterruptedOne) {
  apply(round("Search the rubble field for survivors and deliver first aid to each one", json::array()), false,
        {"search rubble_field"});
  apply(found("survivor_1", 2.0, -3.0), true, {"give kit_1 to survivor_1"});
  apply(found("survivor_2", 4.0, -1.0), true);
  apply(found("survivor_3", 1.5, 1.0), true);

  Planned p = round("Survivor 3 looks worse, help them first", json::array());
  ASSERT_TRUE(p.round.valid()) << dump(p);
  EXPECT_TRUE(p.round.plan.goals.size() >= 3u) << dump(p);
  const std::vector<std::string> expected{"quadruped: STOP", "quadruped: give kit_3 to survivor_3",
                                          "quadruped: resume give kit_1 to survivor_1",
                                          "quadruped: give kit_2 to survivor_2"};
  EXPECT_EQ(p.lines, expected) << dump(p);
  EXPECT_NE(p.round.plan.message.find("Serving survivor_3 first"), std::string::npos) << dump(p);

  // The earlier plan's pending delivery to survivor_2 is replaced, not kept twice.
  apply(p, false);
  interrupt("give kit_1 to survivor_1");
  int pending_for_2 = 0;
  for (const Step& s : mission_.steps())
    if (s.task.find("survivor_2") != std::string::npos && s.state == TASK_PENDING) ++pending_for_2;
  EXPECT_EQ(pending_for_2, 1);
}

TEST_F(DisasterPlans, APriorityForSomethingNoGoalServesIsAnOrdinaryCommand) {
  apply(round("Search the rubble field for survivors and deliver first aid to each one", json::array()), false,
        {"search rubble_field"});
  Planned p = round("help the camp first", json::array());
  EXPECT_EQ(p.round.plan.message.find("first, as asked"), std::string::npos) << dump(p);
}

// `comuros plan` on the benchmark's disaster scenario: the kit the scenario puts
// on the quadruped's back is on it for the planner (robots never reported).
TEST(DisasterBenchmark, TheKitOnTheQuadrupedsBackReachesThePlanner) {
  auto scenario = scenario::load(std::string(COMUROS_SOURCE_DIR) + "/scenarios/benchmark/main/disaster_relief");
  ASSERT_TRUE(scenario.has_value()) << scenario.error().message;
  PlanningSession session(*scenario, BrainOptions{}, builtin);
  ASSERT_TRUE(session.say("quadruped carry the first aid kit to (6, 2)"));
  const ProposedPlan& plan = session.rounds().back().round.plan;
  ASSERT_EQ(plan.goals.size(), 1u) << plan.message;
  EXPECT_NE(plan.goals[0].classification, "infeasible") << plan.goals[0].reason;
  ASSERT_EQ(plan.steps.size(), 1u) << plan.message;
  EXPECT_EQ(plan.steps[0].task, "carry first_aid_kit to (6,2)");
}

}  // namespace
}  // namespace comuros::task_manager
