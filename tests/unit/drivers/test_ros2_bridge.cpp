// The ROS 2 bridge against a peer that speaks only ROS 2's names: it publishes
// nav_msgs Odometry_ on rt/odom and integrates the geometry_msgs Twist_ it
// receives on rt/cmd_vel, in the default partition (like a ROS 2 robot), while
// the agent side talks comuros/driver/* in the test's partition.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "comuros/dds/reader.h"
#include "comuros/dds/request_reply.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/driver_ros2/bridge.h"
#include "comuros/driver_ros2/ros_types.h"
#include "comuros/ids.h"
#include "comuros/testing/isolation.h"

namespace comuros::driver_ros2 {
namespace {

using namespace std::chrono_literals;

// A differential-drive robot as ROS 2 shows it: odometry out, velocity in.
class FakeRos2Robot {
 public:
  explicit FakeRos2Robot(dds::Participant& participant)
      : odom_(participant, dds::TopicDef<Odometry>{"rt/odom", dds::QosOptions::command(10)}),
        cmd_vel_(participant, dds::TopicDef<Twist>{"rt/cmd_vel", dds::QosOptions::command(10)},
                 [this](const Twist& twist) {
                   std::lock_guard<std::mutex> lock(mutex_);
                   linear_ = twist.linear_().x_();
                   angular_ = twist.angular_().z_();
                   ++twists_;
                   if (std::abs(linear_) > 1e-9) ++moving_twists_;
                 }) {
    thread_ = std::thread([this] { run(); });
  }
  ~FakeRos2Robot() {
    stop_ = true;
    thread_.join();
  }
  int twists() {
    std::lock_guard<std::mutex> lock(mutex_);
    return twists_;
  }
  int moving_twists() {
    std::lock_guard<std::mutex> lock(mutex_);
    return moving_twists_;
  }
  double last_linear() {
    std::lock_guard<std::mutex> lock(mutex_);
    return linear_;
  }
  std::pair<double, double> position() {
    std::lock_guard<std::mutex> lock(mutex_);
    return {x_, y_};
  }

 private:
  void run() {
    while (!stop_) {
      Odometry odom;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        x_ += linear_ * std::cos(yaw_) * 0.02;
        y_ += linear_ * std::sin(yaw_) * 0.02;
        yaw_ += angular_ * 0.02;
        odom.header_().frame_id_("odom");
        odom.child_frame_id_("base_footprint");
        odom.pose_().pose_().position_().x_(x_);
        odom.pose_().pose_().position_().y_(y_);
        odom.pose_().pose_().orientation_(quaternion_from_yaw(yaw_));
        odom.twist_().twist_(make_twist(linear_, angular_));
      }
      (void)odom_.write(odom);
      std::this_thread::sleep_for(20ms);
    }
  }

  dds::Writer<Odometry> odom_;
  std::mutex mutex_;
  double x_ = 0.0, y_ = 0.0, yaw_ = 0.0, linear_ = 0.0, angular_ = 0.0;
  int twists_ = 0;
  int moving_twists_ = 0;
  std::atomic<bool> stop_{false};
  dds::Reader<Twist> cmd_vel_;
  std::thread thread_;
};

Arg point(double x, double y) {
  Arg a;
  a.name("target");
  a.kind(ARG_POINT);
  a.x(x);
  a.y(y);
  return a;
}

DriverGoal go_to(double x, double y) {
  DriverGoal goal;
  goal.robot("tb3");
  goal.goal_id(unique_id("goal"));
  goal.primitive("go_to");
  goal.args({point(x, y)});
  return goal;
}

class Ros2BridgeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    isolation_ = comuros::testing::make_isolation();
    dds::ParticipantOptions ros_options = comuros::testing::participant_options(isolation_, "ros");
    ros_options.partition.clear();  // ROS 2 uses no partition
    ros_ = std::make_unique<dds::Participant>(ros_options);
    robot_ = std::make_unique<FakeRos2Robot>(*ros_);
    bridge_side_ = std::make_unique<dds::Participant>(comuros::testing::participant_options(isolation_, "bridge"));
    dds::ParticipantOptions bridge_ros = ros_options;
    bridge_ros.name = "bridge-ros";
    bridge_ros_ = std::make_unique<dds::Participant>(bridge_ros);
    BridgeConfig config;
    config.robot = "tb3";
    config.limits.max_linear_mps = 1.0;
    config.limits.max_angular_rps = 3.0;
    bridge_ = std::make_unique<Ros2Bridge>(*bridge_side_, *bridge_ros_, config);
    agent_ = std::make_unique<dds::Participant>(comuros::testing::participant_options(isolation_, "agent"));
    goals_ = std::make_unique<dds::Requester<DriverGoal, DriverResult>>(*agent_, topics::driver_topics("tb3").goal,
                                                                         topics::driver_topics("tb3").result, "agent/tb3");
    ASSERT_TRUE(bridge_->wait_for_odometry(10s)) << "no Odometry_ from the peer on rt/odom";
  }
  void TearDown() override {
    goals_.reset();
    bridge_.reset();
    robot_.reset();
  }

  comuros::testing::Isolation isolation_;
  std::unique_ptr<dds::Participant> ros_, bridge_side_, bridge_ros_, agent_;
  std::unique_ptr<FakeRos2Robot> robot_;
  std::unique_ptr<Ros2Bridge> bridge_;
  std::unique_ptr<dds::Requester<DriverGoal, DriverResult>> goals_;
};

TEST_F(Ros2BridgeTest, TheRosTypesCarryTheRos2WireNames) {
  geometry_msgs::msg::dds_::Twist_PubSubType twist;
  nav_msgs::msg::dds_::Odometry_PubSubType odom;
  EXPECT_STREQ(twist.getName(), "geometry_msgs::msg::dds_::Twist_");
  EXPECT_STREQ(odom.getName(), "nav_msgs::msg::dds_::Odometry_");
  EXPECT_EQ(dds_topic_name("", "cmd_vel"), "rt/cmd_vel");
  EXPECT_EQ(dds_topic_name("tb3/", "odom"), "rt/tb3/odom");
}

TEST_F(Ros2BridgeTest, GoToDrivesTheRobotWithTwistFromOdometry) {
  std::atomic<int> states{0};
  dds::Reader<DriverState> state_reader(*agent_, topics::driver_topics("tb3").state, [&](const DriverState& s) {
    if (s.robot() == "tb3") ++states;
  });
  auto result = goals_->call(go_to(1.0, 0.5), 30s);
  ASSERT_TRUE(result) << result.error().message;
  EXPECT_EQ(result->code(), DRIVER_OK) << result->message();
  EXPECT_EQ(result->message(), "arrived at (1.00, 0.50)");
  const auto [x, y] = robot_->position();
  EXPECT_NEAR(x, 1.0, 0.1);
  EXPECT_NEAR(y, 0.5, 0.1);
  EXPECT_GT(robot_->moving_twists(), 5);
  EXPECT_TRUE(comuros::testing::eventually([&] { return robot_->last_linear() == 0.0; }, 5s));  // stopped on arrival
  EXPECT_TRUE(comuros::testing::eventually([&] { return states.load() > 0; }, 5s));
  // An unknown primitive is rejected, naming what the bridge offers.
  DriverGoal wrong = go_to(0, 0);
  wrong.primitive("fly");
  auto rejected = goals_->call(wrong, 10s);
  ASSERT_TRUE(rejected);
  EXPECT_EQ(rejected->code(), DRIVER_REJECTED);
  EXPECT_NE(rejected->message().find("go_to"), std::string::npos);
  // A goal naming another robot on tb3's topics is refused, not driven.
  const int twists = robot_->moving_twists();
  DriverGoal misaddressed = go_to(3.0, 0.0);
  misaddressed.robot("burger");
  auto refused = goals_->call(misaddressed, 10s);
  ASSERT_TRUE(refused) << refused.error().message;
  EXPECT_EQ(refused->code(), DRIVER_REJECTED);
  EXPECT_EQ(refused->message(), "a goal for robot 'burger' on comuros/driver/tb3/goal: not run");
  EXPECT_EQ(robot_->moving_twists(), twists);
}

TEST_F(Ros2BridgeTest, ACancelStopsTheRobotAndEndsTheGoalCancelled) {
  dds::Writer<DriverCancel> cancels(*agent_, topics::driver_topics("tb3").cancel);
  ASSERT_TRUE(cancels.wait_for_readers(1, 10s));
  std::optional<Expected<DriverResult>> result;
  std::thread caller([&] { result.emplace(goals_->call(go_to(50.0, 0.0), 30s)); });
  ASSERT_TRUE(comuros::testing::eventually([&] { return robot_->moving_twists() > 3; }, 10s));
  DriverCancel cancel;
  cancel.robot("tb3");
  cancel.reason("stop requested");
  ASSERT_TRUE(cancels.write(cancel));
  caller.join();
  ASSERT_TRUE(result && *result) << (result ? result->error().message : "no call");
  EXPECT_EQ((*result)->code(), DRIVER_CANCELLED);
  EXPECT_EQ((*result)->message(), "cancelled: stop requested");
  EXPECT_TRUE(comuros::testing::eventually([&] { return robot_->last_linear() == 0.0; }, 5s));
  EXPECT_LT(robot_->position().first, 40.0);
}

}  // namespace
}  // namespace comuros::driver_ros2
