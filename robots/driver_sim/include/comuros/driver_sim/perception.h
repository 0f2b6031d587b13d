// What the simulated driver derives from world states without acting:
// its DriverState (pose, posture/arm descriptors, carrying, battery) and, for
// watching robots, RawEvents for objects seen falling off a robot.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "comuros/dds/types.h"

namespace comuros::driver_sim {

// Battery: starts full and drops with the distance travelled.
class Battery {
 public:
  explicit Battery(double per_metre = 0.002) : per_metre_(per_metre) {}
  void update(double x, double y);
  double level() const;
  double distance_m() const { return distance_m_; }

 private:
  double per_metre_;
  double distance_m_ = 0.0;
  std::optional<std::pair<double, double>> last_;
};

// The robot's DriverState from a world state (nullopt if the robot is not in it).
// `team`: the formation the robot belongs to ("" if none); a member reports the team's
// load (and what lies in it) as carried.
std::optional<DriverState> make_driver_state(const WorldState& world, const std::string& robot, bool has_posture,
                                             bool has_arm, double battery,
                                             const std::string& team = "");

// Reports objects that changed from a robot's carrier (or gripper) to the
// floor within the camera range: one event per change, also when the object
// comes into range later while it still lies where it fell.
class FallWatcher {
 public:
  FallWatcher(std::string robot, double camera_range_m);
  std::vector<RawEvent> update(const WorldState& world);

 private:
  std::string robot_;
  double range_;
  std::map<std::string, std::string> support_;    // object -> last support
  std::map<std::string, std::string> unreported_; // object -> robot it fell from, not yet seen
};

}  // namespace comuros::driver_sim
