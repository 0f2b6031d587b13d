// The primitives of the disaster-relief scenario over an in-process world
// (LocalWorld, no DDS): the quadruped's drop_off leaves a kit from its back at
// a survivor, and the drone's search flies a pattern over an area.
#include <gtest/gtest.h>

#include <cmath>
#include <future>

#include "comuros/driver_sim/driver.h"
#include "comuros/ids.h"
#include "comuros/world/local_world.h"
#include "fixture_kinds.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;

class LocalPort : public driver_sim::WorldPort {
 public:
  world::LocalWorld* world = nullptr;
  Expected<WorldReply> call(const WorldCommand& command, std::chrono::milliseconds timeout) override {
    return world->call(command, timeout);
  }
};

Arg text(const std::string& name, const std::string& value) {
  Arg a;
  a.name(name);
  a.kind(ARG_STRING);
  a.text(value);
  return a;
}

// A quadruped at the origin with kit_1 and kit_2 on its back, survivor_1 at (3, 0),
// a drone at (0, 2) and a 4 x 2 m field centred at (2, 4).
scenario::Scenario relief_scenario() {
  scenario::Scenario s;
  s.name = "relief_test";
  s.robots = {testing::kind_robot("dog", "quadruped", 0.0, 0.0), testing::kind_robot("crazy", "drone", 0.0, 2.0)};
  scenario::ObjectSpec kit_1;
  kit_1.name = "kit_1";
  kit_1.on = "dog";
  scenario::ObjectSpec kit_2 = kit_1;
  kit_2.name = "kit_2";
  scenario::ObjectSpec survivor;
  survivor.name = "survivor_1";
  survivor.position = scenario::Point{3.0, 0.0};
  survivor.known = false;
  s.objects = {kit_1, kit_2, survivor};
  scenario::PlaceSpec field;
  field.name = "field";
  field.position = {2.0, 4.0};
  field.size = scenario::Point{4.0, 2.0};
  scenario::PlaceSpec spot;
  spot.name = "spot";
  spot.position = {-3.0, 0.0};
  s.places = {field, spot};
  return s;
}

class DisasterKinds : public ::testing::Test {
 protected:
  void SetUp() override {
    world_ = std::make_unique<world::LocalWorld>(scenario_, 10.0, [this](const WorldState& s) { port_.update(s); });
    port_.world = world_.get();
    ASSERT_TRUE(port_.wait_newer(-1.0, 5s));
  }
  void TearDown() override {
    drivers_.clear();
    world_->stop();
  }
  driver_sim::Driver& driver(const std::string& robot) {
    drivers_.push_back(std::make_unique<driver_sim::Driver>(scenario_, robot, port_, nullptr));
    return *drivers_.back();
  }
  static std::future<DriverResult> submit(driver_sim::Driver& d, const std::string& primitive, std::vector<Arg> args,
                                          bool resume = false) {
    auto promise = std::make_shared<std::promise<DriverResult>>();
    DriverGoal goal;
    goal.robot(d.robot());
    goal.goal_id(unique_id("goal"));
    goal.primitive(primitive);
    goal.args(std::move(args));
    goal.resume(resume);
    d.submit(goal, [promise](DriverResult r) { promise->set_value(std::move(r)); });
    return promise->get_future();
  }
  static DriverResult run(driver_sim::Driver& d, const std::string& primitive, std::vector<Arg> args = {},
                          bool resume = false) {
    auto future = submit(d, primitive, std::move(args), resume);
    EXPECT_EQ(future.wait_for(60s), std::future_status::ready) << primitive << " did not end";
    return future.get();
  }
  world::Entity entity(const std::string& name) {
    return *world_->with_world([&](world::World& w) { return w.entity(name); });
  }

  scenario::Scenario scenario_ = relief_scenario();
  LocalPort port_;
  std::unique_ptr<world::LocalWorld> world_;
  std::vector<std::unique_ptr<driver_sim::Driver>> drivers_;
};

TEST_F(DisasterKinds, DropOffLeavesTheKitAtTheSurvivorAndKeepsTheRest) {
  auto& dog = driver("dog");
  DriverResult left = run(dog, "drop_off", {text("object", "kit_1"), text("target", "survivor_1")});
  ASSERT_EQ(left.code(), DRIVER_OK) << left.message();
  EXPECT_EQ(left.message(), "left kit_1 at survivor_1");
  const world::Entity kit = entity("kit_1");
  EXPECT_EQ(kit.support, "floor");
  EXPECT_EQ(kit.z, 0.0);
  EXPECT_LT(std::hypot(kit.x - 3.0, kit.y - 0.0), 0.2) << kit.x << ", " << kit.y;
  EXPECT_EQ(entity("kit_2").support, "dog") << "the other kit stays on its back";
  // It stays where it was left when the dog walks on.
  ASSERT_EQ(run(dog, "walk_to", {text("target", "spot")}).code(), DRIVER_OK);
  EXPECT_EQ(entity("kit_1").support, "floor");
  EXPECT_NEAR(entity("kit_1").x, kit.x, 1e-9);
  DriverResult again = run(dog, "drop_off", {text("object", "kit_1"), text("target", "survivor_1")});
  EXPECT_EQ(again.code(), DRIVER_FAILED) << "a kit already left is not on the carrier";
  EXPECT_NE(again.message().find("not on my carrier"), std::string::npos) << again.message();
}

TEST_F(DisasterKinds, AnInterruptedDropOffResumesAndDelivers) {
  auto& dog = driver("dog");
  auto first = submit(dog, "drop_off", {text("object", "kit_1"), text("target", "survivor_1")});
  ASSERT_TRUE(port_.wait_newer(port_.latest()->sim_time() + 1.0, 5s));
  dog.cancel("", "stop requested");
  ASSERT_EQ(first.wait_for(30s), std::future_status::ready);
  EXPECT_EQ(first.get().code(), DRIVER_CANCELLED);
  EXPECT_EQ(entity("kit_1").support, "dog") << "not left half-way";
  DriverResult resumed = run(dog, "drop_off", {text("object", "kit_1"), text("target", "survivor_1")}, true);
  ASSERT_EQ(resumed.code(), DRIVER_OK) << resumed.message();
  EXPECT_EQ(entity("kit_1").support, "floor");
}

TEST_F(DisasterKinds, SearchFliesLanesOverTheArea) {
  auto& drone = driver("crazy");
  DriverResult searched = run(drone, "search", {text("area", "field")});
  ASSERT_EQ(searched.code(), DRIVER_OK) << searched.message();
  // 2 m deep with lanes 1.5 m apart: 2 lanes, 4 waypoints, ending at the far corner of the second lane.
  EXPECT_EQ(searched.message(), "searched field (4 waypoints)");
  const world::Entity drone_now = entity("crazy");
  EXPECT_EQ(drone_now.posture, "flying");
  EXPECT_NEAR(drone_now.x, 0.0, 1e-6);
  EXPECT_NEAR(drone_now.y, 5.0, 1e-6);
  EXPECT_EQ(run(drone, "search", {text("area", "nowhere")}).code(), DRIVER_REJECTED);
  EXPECT_EQ(run(driver("dog"), "search", {text("area", "field")}).code(), DRIVER_REJECTED) << "a quadruped has no search";
}

}  // namespace
}  // namespace comuros
