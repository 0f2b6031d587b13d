#include "comuros/perception/observer.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "comuros/perception/renderer.h"

namespace comuros::perception {

namespace {

const EntityState* find(const WorldState& world, const std::string& name) {
  for (const EntityState& entity : world.entities()) {
    if (entity.name() == name) return &entity;
  }
  return nullptr;
}

std::string point_text(double x, double y) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.2f, %.2f)", x, y);
  return text;
}

}  // namespace

Observer::Observer(Scene scene, PerceptionConfig config, std::string robot)
    : scene_(std::move(scene)), config_(std::move(config)), robot_(std::move(robot)) {
  std::set<std::string> seen;
  for (const ObjectLook& look : scene_.objects) {
    if (look.color.empty() || !seen.insert(look.color).second) continue;
    if (config_.detector.threshold(look.color) == nullptr) {
      spdlog::warn("{}: no colour thresholds for '{}' ({} stays unseen)", robot_, look.color, look.name);
      continue;
    }
    colors_.push_back(look.color);
  }
}

std::optional<Frame> Observer::observe(const WorldState& world, unsigned index) const {
  const EntityState* self = find(world, robot_);
  if (self == nullptr) return std::nullopt;
  const Camera camera(config_.camera, self->x(), self->y(), self->z(), self->theta());
  RenderOptions options;
  options.noise_sigma = config_.noise.sigma;
  options.seed = config_.noise.seed + index;
  options.occluders = config_.noise.occluders;
  Frame frame;
  frame.sim_time = world.sim_time();
  const Scene scene = scene_.at(world);
  frame.image = render(scene, world, robot_, camera, options);
  frame.detections = localize(find_blobs(frame.image, config_.detector, colors_), camera, scene, world, robot_,
                              config_.object_size_m);

  // Association: each detection to the unclaimed object of its colour nearest on the map.
  std::set<std::string> claimed;
  for (const Detection& detection : frame.detections) {
    const ObjectLook* best = nullptr;
    double best_distance = std::numeric_limits<double>::infinity();
    for (const ObjectLook& look : scene_.objects) {
      if (look.color != detection.blob.color || claimed.count(look.name) > 0) continue;
      const EntityState* mapped = find(world, look.name);
      const double d = mapped == nullptr ? 1e6
                                         : std::hypot(mapped->x() - detection.position.x(), mapped->y() - detection.position.y());
      if (d < best_distance) {
        best = &look;
        best_distance = d;
      }
    }
    if (best == nullptr) {
      spdlog::debug("{}: a {} thing at {} that is no known object", robot_, detection.blob.color,
                    point_text(detection.position.x(), detection.position.y()));
      continue;
    }
    claimed.insert(best->name);
    Observation observation;
    observation.object(best->name);
    observation.relation(detection.relation);
    observation.support(detection.support);
    observation.has_position(true);
    observation.x(detection.position.x());
    observation.y(detection.position.y());
    observation.confidence(detection.confidence);
    frame.sightings.push_back({observation, detection.near_container});
  }
  return frame;
}

cv::Mat Observer::annotate(const Frame& frame) {
  cv::Mat out = frame.image.clone();
  for (const Detection& detection : frame.detections) {
    cv::rectangle(out, detection.blob.box, cv::Scalar(0, 0, 255), 1);
    const std::string label = detection.relation + " " + detection.support + " " +
                              point_text(detection.position.x(), detection.position.y());
    cv::putText(out, label, detection.blob.box.tl() + cv::Point(0, -3), cv::FONT_HERSHEY_PLAIN, 0.8,
                cv::Scalar(0, 0, 255), 1);
  }
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "t=%.2f s", frame.sim_time);
  cv::putText(out, stamp, cv::Point(4, 14), cv::FONT_HERSHEY_PLAIN, 1.0, cv::Scalar(0, 0, 0), 1);
  return out;
}

std::string describe(const Observation& observation, const std::string& near_container) {
  const std::string at = point_text(observation.x(), observation.y());
  const std::string& support = observation.support();
  if (observation.relation() == "outside") {
    return observation.object() + " outside " + (near_container.empty() ? std::string("its container") : near_container) +
           ", on the floor at " + at;
  }
  if (observation.relation() == "inside") return observation.object() + " inside " + support + " at " + at;
  if (observation.relation() == "held") return observation.object() + " held by " + support.substr(5) + " at " + at;
  if (support == "floor") return observation.object() + " on the floor at " + at;
  return observation.object() + " on " + support + " at " + at;
}

}  // namespace comuros::perception
