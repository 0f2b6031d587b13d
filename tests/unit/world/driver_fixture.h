// What the in-process driver tests share: goal arguments, a world port that
// calls a LocalWorld directly (no DDS), and a fixture that runs primitives of
// simulated drivers against that world.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "comuros/dds/args.h"
#include "comuros/driver_sim/driver.h"
#include "comuros/ids.h"
#include "comuros/world/local_world.h"

namespace comuros::testing {

inline Arg point(const std::string& name, double x, double y) { return dds::point_arg(name, x, y); }
inline Arg text(const std::string& name, const std::string& value) { return dds::string_arg(name, value); }
inline Arg number(const std::string& name, double value) { return dds::number_arg(name, value); }

class LocalPort : public driver_sim::WorldPort {
 public:
  world::LocalWorld* world = nullptr;
  std::chrono::milliseconds delay{0};  // a starved process: every command goes out this much later
  Expected<WorldReply> call(const WorldCommand& command, std::chrono::milliseconds timeout) override {
    if (delay.count() > 0) std::this_thread::sleep_for(delay);
    return world->call(command, timeout);
  }
};

// A LocalWorld of `scenario` at 10x real time and drivers made on demand.
class LocalDrivers : public ::testing::Test {
 protected:
  explicit LocalDrivers(scenario::Scenario scenario) : scenario_(std::move(scenario)) {}

  void SetUp() override {
    world_ = std::make_unique<world::LocalWorld>(scenario_, 10.0, [this](const WorldState& s) { port_.update(s); });
    port_.world = world_.get();
    ASSERT_TRUE(port_.wait_newer(-1.0, std::chrono::seconds(5)));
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
    EXPECT_EQ(future.wait_for(std::chrono::seconds(60)), std::future_status::ready) << primitive << " did not end";
    return future.get();
  }
  world::Entity entity(const std::string& name) {
    return *world_->with_world([&](world::World& w) { return w.entity(name); });
  }

  scenario::Scenario scenario_;
  LocalPort port_;
  std::unique_ptr<world::LocalWorld> world_;
  std::vector<std::unique_ptr<driver_sim::Driver>> drivers_;
};

}  // namespace comuros::testing
