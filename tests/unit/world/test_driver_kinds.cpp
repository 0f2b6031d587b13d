// The simulated driver's primitives for drones, arms that reach and push and
// formation members, over an in-process world (LocalWorld, no DDS), and resume
// only for the identical primitive.
#include <gtest/gtest.h>

#include <cmath>
#include <future>
#include <thread>

#include "comuros/driver_sim/driver.h"
#include "comuros/ids.h"
#include "comuros/world/local_world.h"
#include "driver_fixture.h"
#include "fixture_kinds.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;

using testing::number;
using testing::point;
using testing::text;

class DriverKinds : public testing::LocalDrivers {
 protected:
  DriverKinds() : LocalDrivers(testing::kinds_scenario()) {}
};

TEST_F(DriverKinds, ADroneFlightTakesOffHoversDescribesAndLands) {
  auto& drone = driver("crazy");
  DriverResult hover = run(drone, "hover", {number("seconds", 1.0)});
  EXPECT_EQ(hover.code(), DRIVER_FAILED);
  EXPECT_NE(hover.message().find("not flying"), std::string::npos) << hover.message();
  DriverResult flown = run(drone, "fly_to", {point("target", 1.0, 1.0)});
  EXPECT_EQ(flown.code(), DRIVER_OK) << flown.message();
  EXPECT_EQ(entity("crazy").posture, "flying");
  EXPECT_NEAR(entity("crazy").x, 1.0, 1e-6);
  EXPECT_EQ(run(drone, "hover", {number("seconds", 1.0)}).code(), DRIVER_OK);
  DriverResult seen = run(drone, "describe");
  ASSERT_EQ(seen.code(), DRIVER_OK) << seen.message();
  EXPECT_NE(seen.message().find("cube"), std::string::npos) << seen.message();
  ASSERT_FALSE(seen.values().empty());
  EXPECT_EQ(seen.values()[0].name(), "description");
  EXPECT_EQ(run(drone, "look", {text("object", "cube")}).code(), DRIVER_OK);
  EXPECT_EQ(run(drone, "land").code(), DRIVER_OK);
  EXPECT_EQ(entity("crazy").z, 0.0);
  EXPECT_EQ(run(drone, "hover", {text("seconds", "x")}).code(), DRIVER_REJECTED);
}

TEST_F(DriverKinds, AnArmReachesAndPushesWithinReachOnly) {
  auto& arm = driver("ur5");
  DriverResult near = run(arm, "reach", {text("target", "cube")});
  EXPECT_EQ(near.code(), DRIVER_OK) << near.message();
  DriverResult far = run(arm, "reach", {text("target", "far_box")});
  EXPECT_EQ(far.code(), DRIVER_FAILED);
  EXPECT_NE(far.message().find("arm reaches 0.80 m"), std::string::npos) << far.message();
  DriverResult pushed = run(arm, "push", {text("object", "cube"), text("target", "tray")});
  EXPECT_EQ(pushed.code(), DRIVER_OK) << pushed.message();
  EXPECT_NEAR(entity("cube").x, 3.0, 1e-6);
  EXPECT_NEAR(entity("cube").y, 0.6, 1e-6);
  EXPECT_EQ(run(arm, "go_to", {point("target", 0, 0)}).code(), DRIVER_REJECTED);  // a fixed arm has no go_to
}

TEST_F(DriverKinds, AFormationMemberTakesItsSlotAndFollowsTheLeader) {
  auto& member = driver("omni");
  auto& leader = driver("waffle");
  DriverResult slot = run(member, "take_slot", {text("leader", "waffle"), number("dx", -0.6), number("dy", -0.4)});
  ASSERT_EQ(slot.code(), DRIVER_OK) << slot.message();
  EXPECT_NEAR(entity("omni").x, -0.6, 1e-6);
  EXPECT_NEAR(entity("omni").y, 1.6, 1e-6);
  auto following =
      submit(member, "follow_in_formation", {text("leader", "waffle"), number("dx", -0.6), number("dy", -0.4),
                                             number("seconds", 8.0)});
  EXPECT_EQ(run(leader, "go_to", {point("target", 2.0, 2.0)}).code(), DRIVER_OK);
  ASSERT_EQ(following.wait_for(60s), std::future_status::ready);
  DriverResult followed = following.get();
  EXPECT_EQ(followed.code(), DRIVER_OK) << followed.message();
  EXPECT_NEAR(entity("omni").x, 1.4, 0.1);
  EXPECT_NEAR(entity("omni").y, 1.6, 0.1);
  EXPECT_EQ(run(member, "take_slot", {text("leader", "nobody"), number("dx", 0), number("dy", 0)}).code(),
            DRIVER_REJECTED);
}

TEST_F(DriverKinds, OnlyTheIdenticalPrimitiveResumesTheSavedState) {
  auto& drone = driver("crazy");
  auto long_flight = submit(drone, "fly_to", {point("target", 20.0, 0.0)});
  std::this_thread::sleep_for(500ms);
  drone.cancel("", "test stop");
  ASSERT_EQ(long_flight.wait_for(10s), std::future_status::ready);
  EXPECT_EQ(long_flight.get().code(), DRIVER_CANCELLED);
  // Another target: not the interrupted primitive, so a fresh run (and the saved state stays).
  auto other = submit(drone, "fly_to", {point("target", 0.5, 0.0)}, true);
  ASSERT_EQ(other.wait_for(30s), std::future_status::ready);
  DriverResult fresh = other.get();
  EXPECT_EQ(fresh.code(), DRIVER_OK);
  EXPECT_EQ(fresh.message().find("resumed"), std::string::npos) << fresh.message();
  DriverResult resumed = run(drone, "fly_to", {point("target", 20.0, 0.0)}, true);
  EXPECT_EQ(resumed.code(), DRIVER_OK);
  EXPECT_NE(resumed.message().find("resumed fly_to"), std::string::npos) << resumed.message();
}

}  // namespace
}  // namespace comuros
