#include "comuros/perception/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "comuros/perception/palette.h"

namespace comuros::perception {

namespace {

using Vec3 = Eigen::Vector3d;

// An oriented box: centre (x, y), heading yaw, extent along and across it, from z0 up to z1.
struct Box {
  double x, y, yaw, length, width, z0, z1;
};

std::array<Vec3, 8> corners(const Box& b) {
  const double c = std::cos(b.yaw);
  const double s = std::sin(b.yaw);
  std::array<Vec3, 8> out;
  int i = 0;
  for (double z : {b.z0, b.z1}) {
    for (auto [u, v] : {std::pair{1, 1}, std::pair{-1, 1}, std::pair{-1, -1}, std::pair{1, -1}}) {
      const double dx = u * b.length / 2.0;
      const double dy = v * b.width / 2.0;
      out[static_cast<size_t>(i++)] = Vec3(b.x + c * dx - s * dy, b.y + s * dx + c * dy, z);
    }
  }
  return out;
}

// Sutherland-Hodgman against the near plane, in camera coordinates: geometry that
// reaches behind the camera (the floor, a robot being passed) is cut, not dropped.
std::vector<Vec3> clip_near(const std::vector<Vec3>& polygon) {
  std::vector<Vec3> out;
  const double near = Camera::kNear;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vec3& a = polygon[i];
    const Vec3& b = polygon[(i + 1) % polygon.size()];
    const bool a_in = a.z() >= near;
    const bool b_in = b.z() >= near;
    if (a_in) out.push_back(a);
    if (a_in != b_in) out.push_back(a + (b - a) * ((near - a.z()) / (b.z() - a.z())));
  }
  return out;
}

std::vector<cv::Point> to_pixels(const Camera& camera, const std::vector<Vec3>& camera_points) {
  std::vector<cv::Point> out;
  out.reserve(camera_points.size());
  for (const Vec3& p : camera_points) {
    const cv::Point2d px = camera.pixel_of(p);
    // Far outside the frame is clamped: keeps integer pixels in range, shape unchanged on screen.
    out.emplace_back(static_cast<int>(std::lround(std::clamp(px.x, -1e5, 1e5))),
                     static_cast<int>(std::lround(std::clamp(px.y, -1e5, 1e5))));
  }
  return out;
}

std::vector<Vec3> in_camera(const Camera& camera, const std::vector<Vec3>& world) {
  std::vector<Vec3> out;
  out.reserve(world.size());
  for (const Vec3& p : world) out.push_back(camera.to_camera(p));
  return out;
}

// A flat polygon on a horizontal plane (floor, table top, container floor).
void fill_polygon(cv::Mat& frame, const Camera& camera, const std::vector<Vec3>& world, const cv::Scalar& colour) {
  const auto clipped = clip_near(in_camera(camera, world));
  if (clipped.size() < 3) return;
  const auto pixels = to_pixels(camera, clipped);
  cv::fillPoly(frame, std::vector<std::vector<cv::Point>>{pixels}, colour, cv::LINE_8);
}

void draw_segment(cv::Mat& frame, const Camera& camera, const Vec3& a_world, const Vec3& b_world,
                  const cv::Scalar& colour, int thickness) {
  Vec3 a = camera.to_camera(a_world);
  Vec3 b = camera.to_camera(b_world);
  if (a.z() < Camera::kNear && b.z() < Camera::kNear) return;
  if (a.z() < Camera::kNear) a = a + (b - a) * ((Camera::kNear - a.z()) / (b.z() - a.z()));
  if (b.z() < Camera::kNear) b = b + (a - b) * ((Camera::kNear - b.z()) / (a.z() - b.z()));
  const auto pixels = to_pixels(camera, {a, b});
  cv::line(frame, pixels[0], pixels[1], colour, thickness, cv::LINE_8);
}

// A convex box's silhouette is the convex hull of its (near-clipped) faces.
void fill_box(cv::Mat& frame, const Camera& camera, const Box& box, const cv::Scalar& colour, bool outline) {
  const auto c = corners(box);
  static constexpr int kFaces[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  std::vector<Vec3> points;
  for (const auto& face : kFaces) {
    const auto clipped = clip_near(in_camera(camera, {c[static_cast<size_t>(face[0])], c[static_cast<size_t>(face[1])],
                                                      c[static_cast<size_t>(face[2])], c[static_cast<size_t>(face[3])]}));
    points.insert(points.end(), clipped.begin(), clipped.end());
  }
  if (points.size() < 3) return;
  std::vector<cv::Point> hull;
  cv::convexHull(to_pixels(camera, points), hull);
  if (hull.size() < 3) return;
  cv::fillConvexPoly(frame, hull, colour, cv::LINE_8);
  if (outline) cv::polylines(frame, std::vector<std::vector<cv::Point>>{hull}, true, scenery::kEdge, 1, cv::LINE_8);
}

std::vector<Vec3> rectangle(double x, double y, double size_x, double size_y, double z) {
  return {Vec3(x - size_x / 2, y - size_y / 2, z), Vec3(x + size_x / 2, y - size_y / 2, z),
          Vec3(x + size_x / 2, y + size_y / 2, z), Vec3(x - size_x / 2, y + size_y / 2, z)};
}

void outline_rectangle(cv::Mat& frame, const Camera& camera, const std::vector<Vec3>& corners_world, int thickness) {
  for (size_t i = 0; i < corners_world.size(); ++i) {
    draw_segment(frame, camera, corners_world[i], corners_world[(i + 1) % corners_world.size()], scenery::kEdge,
                 thickness);
  }
}

// `base`: the height it rests on (the world reports 0 for an object put at a table;
// the scene knows the table top).
void draw_object(cv::Mat& frame, const Camera& camera, const Scene& scene, const EntityState& object, double base) {
  const ObjectLook* look = scene.object(object.name());
  const double size = look != nullptr ? look->size_m : 0.12;
  const NamedColor* colour = look != nullptr ? find_color(look->color) : nullptr;
  fill_box(frame, camera, Box{object.x(), object.y(), object.theta(), size, size, base, base + size},
           colour != nullptr ? colour->bgr : scenery::kUncoloured, false);
}

void draw_robot(cv::Mat& frame, const Camera& camera, const RobotBody& body, const EntityState& robot) {
  const double base = robot.z();
  const double top = base + (body.has_carrier ? body.carrier_height(robot.posture()) : body.body_height_m);
  if (body.legged) {
    // Body slab on four legs: what lies behind a quadruped stays visible under it.
    const double slab = std::max(base, top - 0.15);
    const double c = std::cos(robot.theta());
    const double s = std::sin(robot.theta());
    for (auto [u, v] : {std::pair{1, 1}, std::pair{-1, 1}, std::pair{-1, -1}, std::pair{1, -1}}) {
      const double dx = u * (body.length_m / 2.0 - 0.03);
      const double dy = v * (body.width_m / 2.0 - 0.03);
      fill_box(frame, camera, Box{robot.x() + c * dx - s * dy, robot.y() + s * dx + c * dy, robot.theta(), 0.04, 0.04,
                                  base, slab},
               scenery::kRobotBody, false);
    }
    fill_box(frame, camera, Box{robot.x(), robot.y(), robot.theta(), body.length_m, body.width_m, slab, top},
             scenery::kRobotBody, true);
  } else {
    fill_box(frame, camera, Box{robot.x(), robot.y(), robot.theta(), body.length_m, body.width_m, base, top},
             scenery::kRobotBody, true);
  }
  if (body.has_carrier) {
    fill_box(frame, camera,
             Box{robot.x(), robot.y(), robot.theta(), body.carrier_length_m, body.carrier_width_m, top - 0.01, top},
             scenery::kCarrier, true);
  }
}

// Something with volume and the objects that belong to it, drawn together far to near.
struct Group {
  double distance = 0.0;
  const EntityState* robot = nullptr;
  const RobotBody* body = nullptr;
  const Fixture* fixture = nullptr;
  std::vector<const EntityState*> objects;
};

}  // namespace

cv::Mat render(const Scene& scene, const WorldState& world, const std::string& self, const Camera& camera,
               const RenderOptions& options) {
  const CameraSpec& spec = camera.spec();
  cv::Mat frame(spec.height, spec.width, CV_8UC3, cv::Scalar(170, 170, 170));  // above the horizon: a wall
  const Vec3 eye = camera.position();
  fill_polygon(frame, camera, rectangle(eye.x(), eye.y(), 200.0, 200.0, 0.0), scenery::kFloor);

  // Flat things on the floor first: nothing can be under them.
  for (const Fixture& fixture : scene.fixtures) {
    if (fixture.kind == FixtureKind::kMarker) {
      draw_segment(frame, camera, Vec3(fixture.x - 0.1, fixture.y, 0), Vec3(fixture.x + 0.1, fixture.y, 0), scenery::kEdge, 1);
      draw_segment(frame, camera, Vec3(fixture.x, fixture.y - 0.1, 0), Vec3(fixture.x, fixture.y + 0.1, 0), scenery::kEdge, 1);
    } else if (fixture.kind == FixtureKind::kArea) {
      outline_rectangle(frame, camera, rectangle(fixture.x, fixture.y, fixture.size_x_m, fixture.size_y_m, 0.0), 1);
    } else if (fixture.kind == FixtureKind::kContainer) {
      fill_polygon(frame, camera, rectangle(fixture.x, fixture.y, fixture.size_x_m, fixture.size_y_m, fixture.base_z_m + 0.001),
                   scenery::kContainerInside);
    }
  }

  std::vector<Group> groups;
  auto distance_to = [&](double x, double y) { return std::hypot(x - eye.x(), y - eye.y()); };
  for (const EntityState& entity : world.entities()) {
    if (entity.kind() != "robot" || entity.name() == self) continue;
    Group group;
    group.robot = &entity;
    group.body = scene.robot(entity.name());
    group.distance = distance_to(entity.x(), entity.y());
    groups.push_back(group);
  }
  for (const Fixture& fixture : scene.fixtures) {
    if (fixture.kind != FixtureKind::kTable && fixture.kind != FixtureKind::kContainer) continue;
    Group group;
    group.fixture = &fixture;
    group.distance = distance_to(fixture.x, fixture.y);
    groups.push_back(group);
  }
  for (const EntityState& entity : world.entities()) {
    if (entity.kind() != "object" || entity.support() == "held:" + self) continue;
    if (const Fixture* drawn = scene.fixture(entity.name()); drawn != nullptr && !drawn->follows.empty()) continue;
    const std::string& support = entity.support();
    const std::string owner = support.rfind("held:", 0) == 0 ? support.substr(5) : support;
    Group* home = nullptr;
    for (Group& group : groups) {
      if ((group.robot != nullptr && group.robot->name() == owner) ||
          (group.fixture != nullptr && group.fixture->name == owner)) {
        home = &group;
      }
    }
    if (home != nullptr) {
      home->objects.push_back(&entity);
      continue;
    }
    Group group;
    group.objects.push_back(&entity);
    group.distance = distance_to(entity.x(), entity.y());
    groups.push_back(group);
  }
  std::stable_sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) { return a.distance > b.distance; });

  for (const Group& group : groups) {
    if (group.robot != nullptr && group.body != nullptr) draw_robot(frame, camera, *group.body, *group.robot);
    if (group.fixture != nullptr && group.fixture->kind == FixtureKind::kTable) {
      const Fixture& f = *group.fixture;
      fill_box(frame, camera, Box{f.x, f.y, 0.0, f.size_x_m, f.size_y_m, 0.0, f.height_m}, scenery::kTableTop, true);
    }
    const bool on_table = group.fixture != nullptr && group.fixture->kind == FixtureKind::kTable;
    for (const EntityState* object : group.objects) {
      draw_object(frame, camera, scene, *object, on_table ? std::max(object->z(), group.fixture->height_m) : object->z());
    }
    if (group.fixture != nullptr && group.fixture->kind == FixtureKind::kContainer) {
      // Walls as their top edges and corners: the objects inside stay visible over low walls.
      const Fixture& f = *group.fixture;
      const auto top = rectangle(f.x, f.y, f.size_x_m, f.size_y_m, f.height_m);
      const auto bottom = rectangle(f.x, f.y, f.size_x_m, f.size_y_m, 0.0);
      outline_rectangle(frame, camera, top, 2);
      outline_rectangle(frame, camera, bottom, 1);
      for (size_t i = 0; i < 4; ++i) draw_segment(frame, camera, bottom[i], top[i], scenery::kEdge, 1);
    }
  }

  for (const cv::Rect2d& r : options.occluders) {
    const cv::Rect pixels(static_cast<int>(r.x * spec.width), static_cast<int>(r.y * spec.height),
                          static_cast<int>(std::ceil(r.width * spec.width)), static_cast<int>(std::ceil(r.height * spec.height)));
    cv::rectangle(frame, pixels & cv::Rect(0, 0, spec.width, spec.height), scenery::kOccluder, cv::FILLED);
  }
  if (options.noise_sigma > 0.0) {
    cv::Mat noise(frame.size(), CV_16SC3);
    cv::RNG rng(options.seed);
    rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(options.noise_sigma));
    cv::Mat wide;
    frame.convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(frame, CV_8UC3);  // saturates to 0..255
  }
  return frame;
}

}  // namespace comuros::perception
