#include "comuros/perception/scene.h"

#include <algorithm>
#include <cmath>

#include "comuros/perception/palette.h"

namespace comuros::perception {

namespace {

using nlohmann::json;

Error invalid(const std::string& where, const std::string& what) {
  return make_error(ErrorCode::kInvalidArgument, where + ": " + what);
}

RobotBody body_of(const scenario::RobotSpec& spec) {
  RobotBody body;
  body.name = spec.name;
  const json properties = spec.type_definition.value("properties", json::object());
  body.legged = spec.type == "quadruped";
  body.has_carrier = spec.flag("has_carrier");
  body.has_arm = spec.flag("has_arm");
  body.carrier_standing_m = spec.property("carrier_height_standing_m", body.has_carrier ? 0.45 : 0.0);
  body.carrier_sitting_m = spec.property("carrier_height_sitting_m", body.has_carrier ? 0.2 : 0.0);
  // A quadruped's back is its carrier; it is short enough that an object that falls
  // 0.25 m behind its centre (the world's drop rule) lies clear of it.
  body.length_m = body.legged ? 0.4 : 0.3;
  body.width_m = body.legged ? 0.28 : 0.3;
  body.body_height_m = body.has_carrier ? body.carrier_standing_m : 0.2;
  if (spec.flag("can_fly")) {
    body.length_m = 0.2;
    body.width_m = 0.2;
    body.body_height_m = 0.05;
  }
  if (properties.contains("footprint_m") && properties["footprint_m"].is_array() && properties["footprint_m"].size() == 2 &&
      properties["footprint_m"][0].is_number() && properties["footprint_m"][1].is_number()) {
    body.length_m = properties["footprint_m"][0].get<double>();
    body.width_m = properties["footprint_m"][1].get<double>();
  }
  body.body_height_m = spec.property("body_height_m", body.body_height_m);
  body.carrier_length_m = std::min(body.carrier_length_m, body.length_m);
  body.carrier_width_m = std::min(body.carrier_width_m, body.width_m);
  return body;
}

Status read_shape(const json& node, const std::string& where, Fixture& fixture) {
  if (!node.is_object()) return invalid(where, "must be an object {\"kind\": ..., \"size\": [x, y], \"height_m\": h}");
  const std::string kind = node.value("kind", std::string("area"));
  if (kind == "container") fixture.kind = FixtureKind::kContainer;
  else if (kind == "table") fixture.kind = FixtureKind::kTable;
  else if (kind == "area") fixture.kind = FixtureKind::kArea;
  else return invalid(where + ".kind", "'" + kind + "': use container, table or area");
  if (!node.contains("size") || !node["size"].is_array() || node["size"].size() != 2 || !node["size"][0].is_number() ||
      !node["size"][1].is_number()) {
    return invalid(where + ".size", "must be [x, y] in metres");
  }
  fixture.size_x_m = node["size"][0].get<double>();
  fixture.size_y_m = node["size"][1].get<double>();
  if (!(fixture.size_x_m > 0.0) || !(fixture.size_y_m > 0.0)) return invalid(where + ".size", "must be > 0");
  const double default_height = fixture.kind == FixtureKind::kTable ? 0.4 : fixture.kind == FixtureKind::kContainer ? 0.1 : 0.0;
  if (node.contains("height_m") && !node["height_m"].is_number()) return invalid(where + ".height_m", "must be a number");
  fixture.height_m = node.value("height_m", default_height);
  if (fixture.height_m < 0.0) return invalid(where + ".height_m", "must be >= 0");
  return {};
}

}  // namespace

bool Fixture::contains(double px, double py, double margin) const {
  return std::abs(px - x) <= size_x_m / 2.0 + margin && std::abs(py - y) <= size_y_m / 2.0 + margin;
}

const RobotBody* Scene::robot(const std::string& name) const {
  for (const RobotBody& body : robots) {
    if (body.name == name) return &body;
  }
  return nullptr;
}

const Fixture* Scene::fixture(const std::string& name) const {
  for (const Fixture& item : fixtures) {
    if (item.name == name) return &item;
  }
  return nullptr;
}

const ObjectLook* Scene::object(const std::string& name) const {
  for (const ObjectLook& look : objects) {
    if (look.name == name) return &look;
  }
  return nullptr;
}

Scene Scene::at(const WorldState& world) const {
  Scene placed = *this;
  for (Fixture& fixture : placed.fixtures) {
    if (fixture.follows.empty()) continue;
    for (const EntityState& entity : world.entities()) {
      if (entity.name() != fixture.follows) continue;
      fixture.x = entity.x();
      fixture.y = entity.y();
      fixture.base_z_m = entity.z();
    }
  }
  return placed;
}

Expected<Scene> make_scene(const scenario::Scenario& scenario, const json& scenario_root, const std::string& where,
                           double object_size_m) {
  Scene scene;
  for (const scenario::RobotSpec& spec : scenario.robots) scene.robots.push_back(body_of(spec));
  for (const scenario::ObjectSpec& spec : scenario.objects) {
    if (!spec.color.empty() && find_color(spec.color) == nullptr) {
      return invalid(where + ": objects." + spec.name + ".color",
                     "'" + spec.color + "' is not a colour the simulated camera knows (" + palette_names() + ")");
    }
    if (spec.container_size_m) {  // a box: seen as an open container, not as an object
      Fixture box;
      box.name = spec.name;
      box.kind = FixtureKind::kContainer;
      box.size_x_m = (*spec.container_size_m)[0];
      box.size_y_m = (*spec.container_size_m)[1];
      box.height_m = spec.container_height_m;
      box.follows = spec.name;
      if (spec.position) {
        box.x = (*spec.position)[0];
        box.y = (*spec.position)[1];
      }
      scene.fixtures.push_back(box);
      continue;
    }
    scene.objects.push_back({spec.name, spec.color, object_size_m});
  }
  const json places = scenario_root.is_object() ? scenario_root.value("places", json::object()) : json::object();
  for (const scenario::PlaceSpec& spec : scenario.places) {
    Fixture fixture;
    fixture.name = spec.name;
    fixture.x = spec.position[0];
    fixture.y = spec.position[1];
    if (places.contains(spec.name) && places[spec.name].is_object() && places[spec.name].contains("shape")) {
      if (Status s = read_shape(places[spec.name]["shape"], where + ": places." + spec.name + ".shape", fixture); !s) {
        return s.error();
      }
    }
    scene.fixtures.push_back(fixture);
  }
  return scene;
}

}  // namespace comuros::perception
