// A watching robot's camera path: every frame period (simulated) it renders
// and detects (comuros_perception) and raises a RawEvent when the camera sees
// an object on the floor that the team last knew on a robot ("green_object fell
// from robot_dog onto the floor at (x, y)", relation `fell`) or outside the
// container it was in (relation `outside`). The team's knowledge is what robots
// report (DriverState carrying/holding, i.e. the world's supports); where the
// object lies, and whether it is seen at all, comes from the camera only.
// Objects the team does not know of (scenario `known: false`, e.g. survivors)
// raise "found survivor_2 at (x, y)" (relation `found`) the first time the
// camera sees them.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "comuros/dds/types.h"
#include "comuros/perception/frame_writer.h"
#include "comuros/perception/observer.h"

namespace comuros::driver_sim {

class CameraWatcher {
 public:
  CameraWatcher(std::string robot, perception::Observer observer, std::optional<perception::FrameWriter> frames = {});
  // Objects to report once when first seen (not known to the team yet).
  void look_out_for(std::set<std::string> objects) { to_find_ = std::move(objects); }
  std::vector<RawEvent> update(const WorldState& world);
  // The last frame taken (for tests and debugging).
  const std::optional<perception::Frame>& last_frame() const { return last_; }

 private:
  std::string robot_;
  perception::Observer observer_;
  std::optional<perception::FrameWriter> frames_;
  std::optional<double> next_frame_;
  unsigned index_ = 0;
  std::optional<perception::Frame> last_;
  std::map<std::string, std::string> off_robot_;      // object -> robot it left, not yet seen on the floor
  std::map<std::string, std::string> off_container_;  // object -> container it left, not yet seen outside
  std::map<std::string, std::string> support_;        // object -> last support the team knew
  std::set<std::string> to_find_;                     // not found yet
};

}  // namespace comuros::driver_sim
