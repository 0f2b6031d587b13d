// What is known about the world's things apart from where they are now: robot
// bodies and carriers (from the robot types), objects' colours and sizes (from
// the scenario) and the shape of places (containers, tables, floor areas). The
// renderer draws this geometry at the poses of a WorldState; the detector uses
// the same geometry as its map of known carriers and containers.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <comuros_idl/World.h>
#include <nlohmann/json.hpp>

#include "comuros/expected.h"
#include "comuros/scenario/scenario.h"

namespace comuros::perception {

struct RobotBody {
  std::string name;
  double length_m = 0.3;          // along its heading
  double width_m = 0.3;
  double body_height_m = 0.2;     // top of the body (quadrupeds: the carrier, per posture)
  bool legged = false;            // quadrupeds: the body is a slab on legs, the floor shows under it
  bool has_carrier = false;
  double carrier_standing_m = 0.0;
  double carrier_sitting_m = 0.0;
  double carrier_length_m = 0.3;
  double carrier_width_m = 0.22;
  bool has_arm = false;

  double carrier_height(const std::string& posture) const {
    return posture == "sitting" ? carrier_sitting_m : carrier_standing_m;
  }
};

enum class FixtureKind { kMarker, kArea, kTable, kContainer };

// A place with a footprint: an axis-aligned rectangle centred on the place.
struct Fixture {
  std::string name;
  FixtureKind kind = FixtureKind::kMarker;
  double x = 0.0;
  double y = 0.0;
  double size_x_m = 0.0;
  double size_y_m = 0.0;
  double height_m = 0.0;    // tables: top; containers: wall height
  // A container object that moves (a box on a formation): its footprint follows
  // that entity of the world snapshot, its floor is at the entity's height.
  std::string follows;
  double base_z_m = 0.0;
  bool contains(double px, double py, double margin = 0.0) const;
};

struct ObjectLook {
  std::string name;
  std::string color;        // a palette name, or "" (drawn grey, never detected)
  double size_m = 0.12;     // a cube of this edge
};

struct Scene {
  std::vector<RobotBody> robots;
  std::vector<Fixture> fixtures;
  std::vector<ObjectLook> objects;

  const RobotBody* robot(const std::string& name) const;
  const Fixture* fixture(const std::string& name) const;
  const ObjectLook* object(const std::string& name) const;
  // The scene with moving fixtures placed where the snapshot has them.
  Scene at(const WorldState& world) const;
};

// Robots from their type properties (footprint_m [length, width], body_height_m,
// has_carrier, carrier_height_*_m, has_arm), objects from the scenario and place
// shapes from `places.<name>.shape` of the raw scenario file: {"kind":
// "container"|"table"|"area", "size": [x, y], "height_m": h}. Errors name the field.
Expected<Scene> make_scene(const scenario::Scenario& scenario, const nlohmann::json& scenario_root,
                           const std::string& where, double object_size_m);

}  // namespace comuros::perception
