// Crashes: each process of the canonical mission (and one of the formation
// scenario) killed with SIGKILL at a seeded random moment within a window and
// started again, as a supervisor's restart policy would. Every case ends with
// the mission completed; what else must hold depends on the process (see
// docs/reliability.md, "Crashes"). COMUROS_CRASH_SEED=S reproduces a run;
// `test_crash --gtest_repeat=N` sweeps N random moments per process.
#include <gtest/gtest.h>

#include "crash_run.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
using testing::CrashRun;
using testing::eventually;

const std::vector<std::string> kDogCalls{"carry_to", "sit", "stand", "carry_to"};

// The canonical mission's two commands, each once its predecessor started.
void start_canonical_mission(CrashRun& run) {
  run.say("cmd-1", "waffle go to the bottle");
  ASSERT_TRUE(eventually([&] { return run.goal_started("cmd-1"); }, 30s)) << run.dump();
  run.say("cmd-2", "robot_dog carry the green object on your back to (4, 0)");
}

bool completes(CrashRun& run, std::chrono::seconds timeout = 40s) {
  return eventually([&] { return run.goals_completed({"cmd-1", "cmd-2"}); }, timeout);
}

// The world's own account of success: the object is back on the dog, which is at (4, 0).
void expect_world_success(CrashRun& run) {
  const auto dog = run.robot_state("robot_dog");
  ASSERT_TRUE(dog.has_value());
  EXPECT_NEAR(dog->pose().x(), 4.0, 0.35) << run.dump();
  EXPECT_NEAR(dog->pose().y(), 0.0, 0.35) << run.dump();
  EXPECT_NE(std::find(dog->carrying().begin(), dog->carrying().end(), "green_object"), dog->carrying().end())
      << "the green object is not on the dog\n" << run.dump();
}

TEST(Crash, TaskManagerKilledAtARandomMomentResumesFromItsJournalWithoutRepeatingASteps) {
  CrashRun run("task-manager", "hardware_experiment");
  ASSERT_TRUE(run.start()) << run.dump();
  start_canonical_mission(run);
  // Window: from the dog's first goal through the fall, the event and the recovery plan.
  ASSERT_TRUE(eventually([&] { return run.timeline.find("goal", "robot_dog", "carry_to") >= 0; }, 30s)) << run.dump();
  std::this_thread::sleep_for(run.random_delay(4000ms));
  ASSERT_TRUE(run.kill_process("task-manager"));
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(run.restart_process("task-manager"));
  const bool done = completes(run);
  run.report(done && !::testing::Test::HasFailure());
  ASSERT_TRUE(done) << "the mission did not complete after the restart\n" << run.dump();
  EXPECT_TRUE(run.chat_contains("recovered the mission from my journal")) << run.dump();
  EXPECT_EQ(run.steps_assigned_twice(), std::vector<std::string>{}) << run.dump();
  EXPECT_EQ(run.driver_calls("robot_dog"), kDogCalls) << run.dump();
  expect_world_success(run);
}

TEST(Crash, GatewayKilledWithRequestsOutstandingAnswersThemAfterItsRestart) {
  CrashRun run("gateway", "hardware_experiment");
  ASSERT_TRUE(run.start()) << run.dump();
  run.say("cmd-1", "waffle go to the bottle");
  ASSERT_TRUE(eventually([&] { return run.goal_started("cmd-1"); }, 30s)) << run.dump();
  // Killed at a random moment around the second command: the task manager's
  // planning request and the dog agent's robot-code request are outstanding
  // (or not yet sent) while the gateway is down.
  std::this_thread::sleep_for(run.random_delay(300ms));
  ASSERT_TRUE(run.kill_process("llm-gateway"));
  run.say("cmd-2", "robot_dog carry the green object on your back to (4, 0)");
  std::this_thread::sleep_for(1500ms);
  ASSERT_TRUE(run.restart_process("llm-gateway"));
  const bool done = completes(run);
  run.report(done && !::testing::Test::HasFailure());
  ASSERT_TRUE(done) << run.dump();
  EXPECT_EQ(run.steps_assigned_twice(), std::vector<std::string>{}) << run.dump();
  EXPECT_EQ(run.driver_calls("robot_dog"), kDogCalls) << run.dump();
  expect_world_success(run);
}

TEST(Crash, EventClassifierKilledAroundTheFallLosesNoEvent) {
  CrashRun run("classifier", "hardware_experiment");
  ASSERT_TRUE(run.start()) << run.dump();
  start_canonical_mission(run);
  // The dog drops the object 1.5 m from its start (about 1 s at time scale 3):
  // kill the classifier within the second after its first goal, down for 1.5 s,
  // so the camera's report arrives before, during or after the outage.
  ASSERT_TRUE(eventually([&] { return run.timeline.find("goal", "robot_dog", "carry_to") >= 0; }, 30s)) << run.dump();
  std::this_thread::sleep_for(run.random_delay(1200ms));
  ASSERT_TRUE(run.kill_process("event-classifier"));
  std::this_thread::sleep_for(1500ms);
  ASSERT_TRUE(run.restart_process("event-classifier"));
  const bool done = completes(run);
  run.report(done && !::testing::Test::HasFailure());
  ASSERT_TRUE(done) << run.dump();
  EXPECT_GE(run.timeline.find("event", "burger", "", 0, 1), 0) << "the fall reached the task manager as relevant\n"
                                                               << run.dump();
  EXPECT_EQ(run.driver_calls("robot_dog"), kDogCalls) << run.dump();
  expect_world_success(run);
}

TEST(Crash, DriverKilledMidGoalFailsTheGoalCleanlyAndTheStepIsReplanned) {
  CrashRun run("driver", "hardware_experiment");
  ASSERT_TRUE(run.start()) << run.dump();
  run.say("cmd-1", "waffle go to the bottle");
  ASSERT_TRUE(eventually([&] { return run.timeline.find("goal", "waffle", "go_to") >= 0; }, 30s)) << run.dump();
  // The drive to the bottle (about 2.1 m at 0.5 m/s, time scale 3) takes at
  // least 1.4 s of wall time: a kill within 0.9 s of the goal is mid-goal. (A
  // 1.5 s window once killed the driver after the goal had ended.)
  std::this_thread::sleep_for(run.random_delay(900ms));
  ASSERT_LT(run.timeline.find("result", "waffle", "go_to"), 0) << "the goal ended before the kill\n" << run.dump();
  ASSERT_TRUE(run.kill_process("driver-sim/waffle"));
  const auto killed_at = std::chrono::steady_clock::now();
  // The agent notices its driver is gone (DDS lease, about 2 s) and fails the
  // step; it does not wait for the primitive's 120 s timeout.
  ASSERT_TRUE(eventually([&] { return run.robot_reported("waffle", TASK_FAILED); }, 10s)) << run.dump();
  EXPECT_LT(std::chrono::steady_clock::now() - killed_at, 6s);
  ASSERT_TRUE(run.restart_process("driver-sim/waffle"));
  run.say("cmd-2", "robot_dog carry the green object on your back to (4, 0)");
  const bool done = completes(run);
  run.report(done && !::testing::Test::HasFailure());
  ASSERT_TRUE(done) << run.dump();
  EXPECT_TRUE(run.chat_contains("failed")) << run.dump();
  expect_world_success(run);
}

TEST(Crash, RobotAgentKilledMidCarryIsReplannedAndReportsItsRealStateOnReturn) {
  CrashRun run("agent", "hardware_experiment");
  ASSERT_TRUE(run.start()) << run.dump();
  run.say("cmd-1", "waffle go to the bottle");
  ASSERT_TRUE(eventually([&] { return run.timeline.find("goal", "waffle", "go_to") >= 0; }, 30s)) << run.dump();
  std::this_thread::sleep_for(run.random_delay(1500ms));
  ASSERT_TRUE(run.kill_process("robot-agent/waffle"));
  // Its lease runs out: the task manager fails its step and replans it.
  ASSERT_TRUE(eventually([&] { return run.chat_contains("Robot waffle is lost"); }, 10s)) << run.dump();
  ASSERT_TRUE(run.restart_process("robot-agent/waffle"));
  // On return it reports where it really is (the driver stopped it when its agent went away).
  ASSERT_TRUE(eventually([&] {
    const auto state = run.robot_state("waffle");
    return state && state->available();
  }, 10s)) << run.dump();
  run.say("cmd-2", "robot_dog carry the green object on your back to (4, 0)");
  const bool done = completes(run);
  run.report(done && !::testing::Test::HasFailure());
  ASSERT_TRUE(done) << run.dump();
  expect_world_success(run);
}

TEST(Crash, WorldSimKilledMidMissionRestartsFromItsSnapshot) {
  CrashRun run("world", "hardware_experiment");
  ASSERT_TRUE(run.start()) << run.dump();
  start_canonical_mission(run);
  ASSERT_TRUE(eventually([&] { return run.timeline.find("goal", "robot_dog", "carry_to") >= 0; }, 30s)) << run.dump();
  std::this_thread::sleep_for(run.random_delay(3000ms));
  const auto before = run.robot_state("robot_dog");
  ASSERT_TRUE(run.kill_process("world-sim"));
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(run.restart_process("world-sim"));
  const bool done = completes(run);
  run.report(done && !::testing::Test::HasFailure());
  ASSERT_TRUE(done) << run.dump();
  // The restarted world did not put the dog back at its start or fire the fall twice.
  ASSERT_TRUE(before.has_value());
  const auto dog_calls = run.driver_calls("robot_dog");
  EXPECT_LE(std::count(dog_calls.begin(), dog_calls.end(), "sit"), 1) << run.dump();
  expect_world_success(run);
}

// The formation scenario: three robots carry the box in formation, the arm pushes the ball in.
TEST(Crash, FormationTaskManagerKilledMidFormationResumesWithoutRepeatingASteps) {
  CrashRun run("formation-task-manager", "formation_transport");
  ASSERT_TRUE(run.start()) << run.dump();
  run.say("cmd-1", "Deliver the blue ball to (4, 0)");
  ASSERT_TRUE(eventually([&] { return run.timeline.find("goal", "waffle3", "formation_go_to") >= 0; }, 30s))
      << run.dump();
  std::this_thread::sleep_for(run.random_delay(6000ms));
  ASSERT_TRUE(run.kill_process("task-manager"));
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(run.restart_process("task-manager"));
  const bool done = eventually([&] { return run.goals_completed({"cmd-1"}); }, 60s);
  run.report(done && !::testing::Test::HasFailure());
  ASSERT_TRUE(done) << run.dump();
  EXPECT_EQ(run.steps_assigned_twice(), std::vector<std::string>{}) << run.dump();
  for (const char* member : {"waffle3", "burger1", "burger2"}) {
    const auto calls = run.driver_calls(member);
    EXPECT_EQ(std::count(calls.begin(), calls.end(), "formation_carry_to"), 1) << member << "\n" << run.dump();
  }
}

TEST(Crash, FormationFollowerDriverKilledFailsTheTeamStepAndTheTeamIsReplanned) {
  CrashRun run("formation-driver", "formation_transport");
  ASSERT_TRUE(run.start()) << run.dump();
  run.say("cmd-1", "Deliver the blue ball to (4, 0)");
  ASSERT_TRUE(eventually([&] { return run.timeline.find("goal", "burger2", "formation_go_to") >= 0; }, 30s))
      << run.dump();
  std::this_thread::sleep_for(run.random_delay(2000ms));
  ASSERT_TRUE(run.kill_process("driver-sim/burger2"));
  ASSERT_TRUE(eventually([&] { return run.robot_reported("burger2", TASK_FAILED); }, 10s)) << run.dump();
  ASSERT_TRUE(run.restart_process("driver-sim/burger2"));
  const bool done = eventually([&] { return run.goals_completed({"cmd-1"}); }, 75s);
  run.report(done && !::testing::Test::HasFailure());
  ASSERT_TRUE(done) << run.dump();
}

}  // namespace
}  // namespace comuros
