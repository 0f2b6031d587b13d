#include "comuros/perception/localizer.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include <opencv2/imgproc.hpp>

namespace comuros::perception {

namespace {

constexpr double kHeldAhead_m = 0.2;   // the world holds objects this far ahead of the robot ...
constexpr double kHeldHeight_m = 0.25; // ... at this height
constexpr double kHeldRadius_m = 0.15;

// A surface an object may rest on: its height and whether a point lies on it.
struct Surface {
  double height = 0.0;
  std::string relation;
  std::string support;
  std::function<bool(double, double)> holds;
};

// Point (px, py) within the rectangle (centre, yaw, length x width) grown by margin.
bool in_oriented_rect(double px, double py, double cx, double cy, double yaw, double length, double width,
                      double margin) {
  const double dx = px - cx;
  const double dy = py - cy;
  const double along = std::cos(yaw) * dx + std::sin(yaw) * dy;
  const double across = -std::sin(yaw) * dx + std::cos(yaw) * dy;
  return std::abs(along) <= length / 2.0 + margin && std::abs(across) <= width / 2.0 + margin;
}

double rect_distance(const Fixture& f, double px, double py) {
  const double dx = std::max(0.0, std::abs(px - f.x) - f.size_x_m / 2.0);
  const double dy = std::max(0.0, std::abs(py - f.y) - f.size_y_m / 2.0);
  return std::hypot(dx, dy);
}

std::vector<Surface> surfaces(const Scene& scene, const WorldState& world, const std::string& self, double size) {
  std::vector<Surface> out;
  // An object's centre may overhang a footprint by up to half its size and still rest on it.
  const double margin = size / 2.0;
  for (const EntityState& entity : world.entities()) {
    if (entity.kind() != "robot" || entity.name() == self) continue;
    const RobotBody* body = scene.robot(entity.name());
    if (body == nullptr) continue;
    if (body->has_carrier) {
      const double x = entity.x(), y = entity.y(), yaw = entity.theta();
      const double length = body->carrier_length_m, width = body->carrier_width_m;
      out.push_back({entity.z() + body->carrier_height(entity.posture()), "on", entity.name(),
                     [=](double px, double py) { return in_oriented_rect(px, py, x, y, yaw, length, width, margin); }});
    }
    if (body->has_arm) {
      const double hx = entity.x() + std::cos(entity.theta()) * kHeldAhead_m;
      const double hy = entity.y() + std::sin(entity.theta()) * kHeldAhead_m;
      out.push_back({entity.z() + kHeldHeight_m, "held", "held:" + entity.name(),
                     [=](double px, double py) { return std::hypot(px - hx, py - hy) <= kHeldRadius_m; }});
    }
  }
  for (const Fixture& fixture : scene.fixtures) {
    if (fixture.kind == FixtureKind::kTable) {
      out.push_back({fixture.height_m, "on", fixture.name,
                     [&fixture, margin](double px, double py) { return fixture.contains(px, py, margin); }});
    } else if (fixture.kind == FixtureKind::kContainer) {
      // Inside: the centre within the walls (the object may lean on a wall).
      out.push_back({fixture.base_z_m, "inside", fixture.name,
                     [&fixture](double px, double py) { return fixture.contains(px, py, 0.0); }});
    }
  }
  // Higher surfaces first: a ray from above meets them before the ones below.
  std::stable_sort(out.begin(), out.end(), [](const Surface& a, const Surface& b) { return a.height > b.height; });
  out.push_back({0.0, "on", "floor", [](double, double) { return true; }});
  return out;
}

// How large the whole cube would appear there: its projected silhouette, averaged over
// two headings (the camera does not know how the cube is turned).
double whole_area_px(const Camera& camera, const Eigen::Vector3d& centre, double size) {
  double total = 0.0;
  for (double yaw : {0.0, std::numbers::pi / 4.0}) {
    std::vector<cv::Point2f> points;
    for (int i = 0; i < 8; ++i) {
      const double u = (i & 1) ? 0.5 : -0.5;
      const double v = (i & 2) ? 0.5 : -0.5;
      const double w = (i & 4) ? 0.5 : -0.5;
      const Eigen::Vector3d corner(centre.x() + size * (std::cos(yaw) * u - std::sin(yaw) * v),
                                   centre.y() + size * (std::sin(yaw) * u + std::cos(yaw) * v), centre.z() + size * w);
      if (auto pixel = camera.project(corner)) points.emplace_back(static_cast<float>(pixel->x), static_cast<float>(pixel->y));
    }
    if (points.size() < 3) return 1.0;
    std::vector<cv::Point2f> hull;
    cv::convexHull(points, hull);
    total += cv::contourArea(hull);
  }
  return std::max(total / 2.0, 1.0);
}

}  // namespace

std::vector<Detection> localize(const std::vector<Blob>& blobs, const Camera& camera, const Scene& scene,
                                const WorldState& world, const std::string& self, double object_size_m) {
  std::vector<Detection> out;
  const auto candidates = surfaces(scene, world, self, object_size_m);
  for (const Blob& blob : blobs) {
    for (const Surface& surface : candidates) {
      // The centroid ray is aimed at the cube's centre, half a cube above its surface.
      auto centre = camera.on_plane(blob.centroid, surface.height + object_size_m / 2.0);
      if (!centre || !surface.holds(centre->x(), centre->y())) continue;
      Detection detection;
      detection.blob = blob;
      detection.position = *centre;
      detection.relation = surface.relation;
      detection.support = surface.support;
      detection.distance_m = (centre->head<2>() - camera.robot_xy()).norm();
      if (surface.support == "floor") {
        const Fixture* nearest = nullptr;
        for (const Fixture& fixture : scene.fixtures) {
          if (fixture.kind != FixtureKind::kContainer) continue;
          const double d = rect_distance(fixture, centre->x(), centre->y());
          if (d <= kOutsideMargin_m && (nearest == nullptr || d < rect_distance(*nearest, centre->x(), centre->y()))) {
            nearest = &fixture;
          }
        }
        if (nearest != nullptr) {
          detection.relation = "outside";
          detection.near_container = nearest->name;
        }
      }
      detection.confidence = std::clamp(blob.area_px / whole_area_px(camera, *centre, object_size_m), 0.0, 1.0);
      if (detection.distance_m <= camera.spec().range_m) out.push_back(std::move(detection));
      break;
    }
  }
  return out;
}

}  // namespace comuros::perception
