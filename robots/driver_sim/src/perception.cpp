#include "comuros/driver_sim/perception.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "comuros/clock.h"
#include "comuros/driver_sim/port.h"
#include "comuros/ids.h"

namespace comuros::driver_sim {

namespace {

KeyValue kv(const std::string& key, const std::string& value) {
  KeyValue out;
  out.key(key);
  out.value(value);
  return out;
}

bool is_robot(const WorldState& world, const std::string& name) {
  const EntityState* entity = find_entity(world, name);
  return entity != nullptr && entity->kind() == "robot";
}

// The robot an object was on or in: "robot_dog" or "held:waffle" -> robot name, else "".
std::string robot_support(const WorldState& world, const std::string& support) {
  const std::string name = support.rfind("held:", 0) == 0 ? support.substr(5) : support;
  return is_robot(world, name) ? name : "";
}

}  // namespace

void Battery::update(double x, double y) {
  if (last_) distance_m_ += std::hypot(x - last_->first, y - last_->second);
  last_ = std::make_pair(x, y);
}

double Battery::level() const { return std::clamp(1.0 - distance_m_ * per_metre_, 0.0, 1.0); }

std::optional<DriverState> make_driver_state(const WorldState& world, const std::string& robot, bool has_posture,
                                             bool has_arm, double battery, const std::string& team) {
  const EntityState* self = find_entity(world, robot);
  if (self == nullptr) return std::nullopt;
  DriverState out;
  out.robot(robot);
  Pose2D pose;
  pose.x(self->x());
  pose.y(self->y());
  pose.theta(self->theta());
  out.pose(pose);
  if (has_posture) {
    const std::string& posture = self->posture();
    if (posture == "landed" || posture == "flying") {  // drones: flight state and altitude, not a posture
      char altitude[32];
      std::snprintf(altitude, sizeof altitude, "%.2f", self->z());
      out.descriptors().push_back(kv("flight", posture));
      out.descriptors().push_back(kv("altitude_m", altitude));
    } else {
      out.descriptors().push_back(kv("posture", posture.empty() ? "standing" : posture));
    }
  }
  bool holding = false;
  auto rides_on_me = [&](const std::string& support) { return support == robot || (!team.empty() && support == team); };
  for (const EntityState& entity : world.entities()) {
    if (entity.kind() != "object") continue;
    if (rides_on_me(entity.support())) out.carrying().push_back(entity.name());
    // In a container that rides on me.
    if (const EntityState* under = find_entity(world, entity.support());
        under != nullptr && under->kind() == "object" && rides_on_me(under->support())) {
      out.carrying().push_back(entity.name());
    }
    if (entity.support() == "held:" + robot) {
      out.holding().push_back(entity.name());
      holding = true;
    }
  }
  if (has_arm) out.descriptors().push_back(kv("arm", holding ? "holding" : "empty"));
  out.battery(battery);
  out.stamp(wall_now_s());
  return out;
}

FallWatcher::FallWatcher(std::string robot, double camera_range_m) : robot_(std::move(robot)), range_(camera_range_m) {}

std::vector<RawEvent> FallWatcher::update(const WorldState& world) {
  std::vector<RawEvent> events;
  const EntityState* self = find_entity(world, robot_);
  for (const EntityState& entity : world.entities()) {
    if (entity.kind() != "object") continue;
    auto previous = support_.find(entity.name());
    if (previous != support_.end() && previous->second != entity.support()) {
      const std::string from = robot_support(world, previous->second);
      unreported_.erase(entity.name());
      if (!from.empty() && entity.support() == "floor") unreported_[entity.name()] = from;
    }
    support_[entity.name()] = entity.support();
    auto pending = unreported_.find(entity.name());
    if (pending == unreported_.end() || self == nullptr) continue;
    if (std::hypot(entity.x() - self->x(), entity.y() - self->y()) > range_) continue;  // not seen (yet)
    char where[64];
    std::snprintf(where, sizeof where, "(%.2f, %.2f)", entity.x(), entity.y());
    RawEvent event;
    event.id(unique_id("event-" + robot_));
    event.source(robot_);
    event.text(entity.name() + " fell from " + pending->second + " onto the floor at " + where);
    event.stamp(wall_now_s());
    Observation observation;
    observation.object(entity.name());
    observation.relation("fell");
    observation.support("floor");
    observation.has_position(true);
    observation.x(entity.x());
    observation.y(entity.y());
    observation.confidence(1.0);
    event.observations().push_back(observation);
    events.push_back(std::move(event));
    unreported_.erase(pending);
  }
  return events;
}

}  // namespace comuros::driver_sim
