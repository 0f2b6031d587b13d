// A CoMuRoS driver for a ROS 2 differential-drive robot over plain DDS: it
// serves comuros/driver/<robot>/* for one robot and drives the robot through ROS 2's
// own topics and type names, rt/<ns>/cmd_vel (geometry_msgs::msg::dds_::Twist_)
// out and rt/<ns>/odom (nav_msgs::msg::dds_::Odometry_) in. No ROS installation
// is needed on either side; the ROS side is a separate participant in the ROS
// domain without a partition, as ROS 2 nodes have none.
//
// Primitives: go_to(target: point {x, y} in the odom frame, or text "(x, y)"),
// stop(). One goal at a time; a repeated goal id gets the same result; a cancel
// sends a zero Twist and ends the goal DRIVER_CANCELLED (a later resume=true
// go_to continues to the same target); no odometry for `odom_timeout` fails
// the goal (and stops the robot); a goal whose header deadline passes stops.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "comuros/dds/participant.h"
#include "comuros/driver_ros2/go_to_controller.h"

namespace comuros::driver_ros2 {

struct BridgeConfig {
  std::string robot;
  std::string ros_namespace;                        // "" -> rt/cmd_vel, "/tb3" -> rt/tb3/cmd_vel
  ControllerLimits limits;
  std::chrono::milliseconds odom_timeout{2000};
  std::chrono::milliseconds control_period{50};
};

class Ros2Bridge {
 public:
  // `comuros` carries the driver topics (COMUROS_DOMAIN/PARTITION); `ros` the
  // ROS 2 topics (may be the same participant when it has no partition).
  Ros2Bridge(dds::Participant& comuros, dds::Participant& ros, BridgeConfig config);
  ~Ros2Bridge();  // shutdown()
  Ros2Bridge(const Ros2Bridge&) = delete;
  Ros2Bridge& operator=(const Ros2Bridge&) = delete;

  // True once odometry has arrived from the robot.
  bool wait_for_odometry(std::chrono::milliseconds timeout) const;
  // Cancels a running goal ("driver stopping"), sends a zero Twist, stops the threads.
  void shutdown();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace comuros::driver_ros2
