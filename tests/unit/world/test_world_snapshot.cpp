// The world's snapshot (comuros-world-sim --snapshot): a world restored from
// the file of another has every robot and object where it was, and a
// disruption that fired does not fire again.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>

#include "comuros/world/snapshot_file.h"
#include "comuros/world/world.h"
#include "fixture_scenario.h"

namespace comuros::world {
namespace {

constexpr double kDt = 0.05;

void step_until(World& world, const std::function<bool()>& done, double max_s) {
  const double until = world.sim_time() + max_s;
  while (!done() && world.sim_time() < until) {
    world.step(kDt);
    for (auto& [finished, result] : world.take_finished()) finished(result);
  }
}

Command move(const std::string& robot, double x, double y) {
  Command c;
  c.robot = robot;
  c.op = Op::kMoveTo;
  c.x = x;
  c.y = y;
  return c;
}

struct SnapshotFile : ::testing::Test {
  std::filesystem::path file = std::filesystem::temp_directory_path() /
                               ("comuros-world-snapshot-" + std::to_string(getpid()) + "-" +
                                ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".json");
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove(file, ignored);
  }
};

TEST_F(SnapshotFile, ARestoredWorldContinuesWhereItWasAndTheFallDoesNotFireTwice) {
  World before(testing::hardware_scenario());
  bool walked = false;
  before.command(move("robot_dog", 2.5, 0.0), [&](const OpResult& r) { walked = r.ok; });
  step_until(before, [&] { return walked; }, 20.0);
  ASSERT_TRUE(walked);
  ASSERT_EQ(before.fired_disruptions().size(), 1u) << "the green object fell on the way";
  ASSERT_TRUE(save_snapshot(file, before.snapshot()));

  auto loaded = load_snapshot(file);
  ASSERT_TRUE(loaded) << loaded.error().message;
  ASSERT_TRUE(loaded->has_value());
  World after(testing::hardware_scenario());
  ASSERT_TRUE(after.restore(**loaded));
  EXPECT_DOUBLE_EQ(after.sim_time(), before.sim_time());
  for (const char* name : {"robot_dog", "waffle", "green_object"}) {
    const auto was = before.entity(name);
    const auto is = after.entity(name);
    ASSERT_TRUE(was && is) << name;
    EXPECT_NEAR(is->x, was->x, 1e-9) << name;
    EXPECT_NEAR(is->y, was->y, 1e-9) << name;
    EXPECT_EQ(is->support, was->support) << name;
    EXPECT_EQ(is->posture, was->posture) << name;
  }
  EXPECT_EQ(after.fired_disruptions(), before.fired_disruptions());
  // Walking on from there does not drop anything again.
  bool walked_on = false;
  after.command(move("robot_dog", 3.5, 0.0), [&](const OpResult& r) { walked_on = r.ok; });
  step_until(after, [&] { return walked_on; }, 20.0);
  EXPECT_TRUE(walked_on);
  EXPECT_TRUE(after.take_notes().empty()) << "no disruption fired after the restore";
}

TEST_F(SnapshotFile, AMissingFileIsAFirstStartAndABadOneIsAClearError) {
  auto missing = load_snapshot(file);
  ASSERT_TRUE(missing);
  EXPECT_FALSE(missing->has_value());
  std::ofstream(file) << "{not json";
  auto bad = load_snapshot(file);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find(file.string()), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("delete it"), std::string::npos) << bad.error().message;
  World::Snapshot other;
  other.world = "somewhere_else";
  World world(testing::hardware_scenario());
  const Status refused = world.restore(other);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("somewhere_else"), std::string::npos);
}

}  // namespace
}  // namespace comuros::world
