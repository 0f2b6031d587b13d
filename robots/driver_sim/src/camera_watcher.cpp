#include "comuros/driver_sim/camera_watcher.h"

#include <cstdio>

#include <spdlog/spdlog.h>

#include "comuros/clock.h"
#include "comuros/driver_sim/port.h"
#include "comuros/ids.h"

namespace comuros::driver_sim {

namespace {

// "robot_dog" or "held:waffle" -> the robot's name when it is one of the world's robots, else "".
std::string robot_of(const WorldState& world, const std::string& support) {
  const std::string name = support.rfind("held:", 0) == 0 ? support.substr(5) : support;
  const EntityState* entity = find_entity(world, name);
  return entity != nullptr && entity->kind() == "robot" ? name : "";
}

}  // namespace

CameraWatcher::CameraWatcher(std::string robot, perception::Observer observer,
                             std::optional<perception::FrameWriter> frames)
    : robot_(std::move(robot)), observer_(std::move(observer)), frames_(std::move(frames)) {}

std::vector<RawEvent> CameraWatcher::update(const WorldState& world) {
  // What the team knows: supports as robots report them. A change away from a robot
  // or a container makes the object worth looking for; the camera decides where it is.
  for (const EntityState& entity : world.entities()) {
    if (entity.kind() != "object") continue;
    auto previous = support_.find(entity.name());
    if (previous != support_.end() && previous->second != entity.support()) {
      off_robot_.erase(entity.name());
      off_container_.erase(entity.name());
      const std::string from_robot = robot_of(world, previous->second);
      const perception::Fixture* from_fixture = observer_.scene().fixture(previous->second);
      if (!from_robot.empty() && robot_of(world, entity.support()).empty()) {
        off_robot_[entity.name()] = from_robot;
      } else if (from_fixture != nullptr && from_fixture->kind == perception::FixtureKind::kContainer &&
                 robot_of(world, entity.support()).empty()) {
        off_container_[entity.name()] = from_fixture->name;
      }
    }
    support_[entity.name()] = entity.support();
  }

  std::vector<RawEvent> events;
  const double period = observer_.config().camera.frame_period_s;
  if (next_frame_ && world.sim_time() < *next_frame_) return events;
  next_frame_ = world.sim_time() + period;
  auto frame = observer_.observe(world, index_++);
  if (!frame) return events;
  if (frames_) {
    if (Status s = frames_->write(*frame); !s) spdlog::warn("{}: {}", robot_, s.error().message);
  }
  for (const perception::Sighting& sighting : frame->sightings) {
    const Observation& seen = sighting.observation;
    std::string text;
    Observation observation = seen;
    if (auto unknown = to_find_.find(seen.object()); unknown != to_find_.end()) {
      char where[64];
      std::snprintf(where, sizeof where, "(%.2f, %.2f)", seen.x(), seen.y());
      text = "found " + seen.object() + " at " + where;
      observation.relation("found");
      to_find_.erase(unknown);
    } else if (seen.support() != "floor") {
      continue;
    } else if (auto fell = off_robot_.find(seen.object()); fell != off_robot_.end()) {
      char where[64];
      std::snprintf(where, sizeof where, "(%.2f, %.2f)", seen.x(), seen.y());
      text = seen.object() + " fell from " + fell->second + " onto the floor at " + where;
      observation.relation("fell");
      off_robot_.erase(fell);
    } else if (auto left = off_container_.find(seen.object());
               left != off_container_.end() && seen.relation() == "outside") {
      text = perception::describe(seen, left->second);
      off_container_.erase(left);
    } else {
      continue;
    }
    RawEvent event;
    event.id(unique_id("event-" + robot_));
    event.source(robot_);
    event.text(text);
    event.stamp(wall_now_s());
    event.observations().push_back(observation);
    events.push_back(std::move(event));
  }
  last_ = std::move(frame);
  return events;
}

}  // namespace comuros::driver_sim
