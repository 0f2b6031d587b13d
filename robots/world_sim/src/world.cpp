#include "comuros/world/world.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

namespace comuros::world {

namespace {

constexpr double kEpsilon = 1e-6;
constexpr double kHeldAhead = 0.2;   // where a held object is, ahead of its robot
constexpr double kHeldHeight = 0.25;

Eigen::Vector2d heading(double theta) { return {std::cos(theta), std::sin(theta)}; }

std::string point_text(const Eigen::Vector2d& p) { return "(" + format_m(p.x()) + ", " + format_m(p.y()) + ")"; }

}  // namespace

std::string format_m(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", value);
  return buffer;
}

RobotParams RobotParams::from_spec(const scenario::RobotSpec& spec) {
  RobotParams p;
  p.type = spec.type;
  p.speed_mps = spec.property("speed_mps", p.speed_mps);
  p.has_carrier = spec.flag("has_carrier");
  p.carrier_height_standing_m = spec.property("carrier_height_standing_m", 0.45);
  p.carrier_height_sitting_m = spec.property("carrier_height_sitting_m", 0.2);
  p.can_fly = spec.flag("can_fly");
  p.fixed_base = spec.flag("fixed_base");
  p.holonomic = spec.flag("holonomic");
  const bool legged = spec.type == "quadruped" ||
                      spec.type_definition.value("properties", nlohmann::json::object()).contains("sit_time_s");
  if (p.can_fly) {
    p.postures = {"landed", "flying"};
    p.resting_posture = "landed";
  } else if (legged) {
    p.postures = {"sitting", "standing"};
    p.resting_posture = "sitting";
  }
  p.has_posture = !p.postures.empty();
  p.cruise_altitude_m = spec.property("cruise_altitude_m", p.can_fly ? 1.5 : 0.0);
  p.take_off_time_s = spec.property("take_off_time_s", p.take_off_time_s);
  p.land_time_s = spec.property("land_time_s", p.land_time_s);
  p.sit_time_s = spec.property("sit_time_s", p.sit_time_s);
  p.stand_time_s = spec.property("stand_time_s", p.stand_time_s);
  p.has_arm = spec.flag("has_arm");
  p.arm_reach_m = spec.property("arm_reach_m", p.has_arm ? 0.4 : 0.0);
  p.arm_max_height_m = spec.property("arm_max_height_m", p.has_arm ? 0.3 : 0.0);
  p.pick_time_s = spec.property("pick_time_s", p.pick_time_s);
  p.place_time_s = spec.property("place_time_s", p.place_time_s);
  p.push_speed_mps = spec.property("push_speed_mps", p.push_speed_mps);
  if (!(p.push_speed_mps > 0.0)) p.push_speed_mps = 0.2;
  p.camera_range_m = spec.property("camera_range_m", 0.0);
  p.approach_distance_m = spec.property("approach_distance_m", p.approach_distance_m);
  if (!(p.speed_mps > 0.0)) p.speed_mps = 0.5;
  return p;
}

World::World(const scenario::Scenario& scenario) : name_(scenario.name) {
  for (const scenario::RobotSpec& spec : scenario.robots) {
    Robot robot;
    robot.name = spec.name;
    robot.params = RobotParams::from_spec(spec);
    robot.position = {spec.start[0], spec.start[1]};
    robot.theta = spec.start[2];
    robot.start = robot.position;
    if (robot.params.can_fly) {
      const bool flying = spec.initial_state.is_object() && spec.initial_state.value("flight_state", "") == "flying";
      robot.posture = flying ? "flying" : "landed";
    } else if (robot.params.has_posture) {
      const bool sitting = spec.initial_state.is_object() && spec.initial_state.value("pose_state", "") == "sitting";
      robot.posture = sitting ? "sitting" : "standing";
    }
    robots_.push_back(std::move(robot));
  }
  for (const scenario::TeamSpec& spec : scenario.teams) {
    Team team;
    team.name = spec.name;
    team.leader = spec.leader;
    for (const scenario::TeamMember& member : spec.members) {
      team.members.emplace_back(member.robot, Eigen::Vector2d{member.offset[0], member.offset[1]});
    }
    const nlohmann::json properties = spec.type_definition.value("properties", nlohmann::json::object());
    team.carrier_height = properties.value("carrier_height_m", team.carrier_height);
    team.break_distance = properties.value("break_distance_m", team.break_distance);
    teams_.push_back(std::move(team));
  }
  for (const scenario::ObjectSpec& spec : scenario.objects) {
    Object object;
    object.name = spec.name;
    object.support = spec.on.empty() ? "floor" : spec.on;
    if (spec.position) object.position = {(*spec.position)[0], (*spec.position)[1]};
    if (spec.container_size_m) object.container_size = Eigen::Vector2d{(*spec.container_size_m)[0], (*spec.container_size_m)[1]};
    object.container_height = spec.container_height_m;
    objects_.push_back(std::move(object));
  }
  for (const scenario::PlaceSpec& spec : scenario.places) {
    places_.push_back(Place{spec.name, {spec.position[0], spec.position[1]}});
  }
  for (const scenario::DisruptionSpec& spec : scenario.disruptions) disruptions_.push_back(Disruption{spec, false});
  update_teams();
  update_carried();
}

// ---------------------------------------------------------------------------
// Commands

void World::command(const Command& command, Completion done) {
  if (command.robot == "human" && find_robot("human") == nullptr && command.op == Op::kPlaceOn) {
    human_place(command, std::move(done));
    return;
  }
  Robot* robot = find_robot(command.robot);
  if (robot == nullptr) {
    finish_now(done, OpResult::failure("unknown robot '" + command.robot + "'"));
    return;
  }
  switch (command.op) {
    case Op::kMoveTo:
      move_to(*robot, command, std::move(done));
      return;
    case Op::kHalt:
      if (robot->activity != Activity::kNone) finish(*robot, OpResult::failure("halted"));
      finish_now(done, OpResult::success());
      return;
    case Op::kSetPosture:
      set_posture(*robot, command, std::move(done));
      return;
    case Op::kPick:
      pick(*robot, command, std::move(done));
      return;
    case Op::kPlaceOn:
      place_on(*robot, command, std::move(done));
      return;
    case Op::kLook:
      finish_now(done, look(*robot));
      return;
    case Op::kPush:
      push(*robot, command, std::move(done));
      return;
  }
  finish_now(done, OpResult::failure("unknown operation"));
}

void World::move_to(Robot& robot, const Command& command, Completion done) {
  if (!std::isfinite(command.x) || !std::isfinite(command.y) || !std::isfinite(command.stop_distance)) {
    finish_now(done, OpResult::failure("move target must be finite numbers"));
    return;
  }
  if (robot.activity != Activity::kNone && robot.activity != Activity::kMoving) {
    finish_now(done, OpResult::failure(busy_description(robot) + "; it cannot move meanwhile"));
    return;
  }
  if (robot.params.fixed_base) {
    finish_now(done, OpResult::failure(robot.name + " is a fixed arm; its base cannot move"));
    return;
  }
  if (robot.posture == "sitting") {
    finish_now(done, OpResult::failure(robot.name + " is sitting; it must stand before walking"));
    return;
  }
  if (robot.posture == "landed") {
    finish_now(done, OpResult::failure(robot.name + " has landed; it must take off before flying"));
    return;
  }
  if (robot.activity == Activity::kMoving) finish(robot, OpResult::failure("superseded"));
  const Eigen::Vector2d target{command.x, command.y};
  const double stop = std::max(0.0, command.stop_distance);
  if ((target - robot.position).norm() <= stop + kEpsilon) {
    finish_now(done, OpResult::success());
    return;
  }
  robot.activity = Activity::kMoving;
  robot.done = std::move(done);
  robot.target = target;
  robot.stop_distance = stop;
  robot.speed_limit = std::isfinite(command.speed_mps) ? std::max(0.0, command.speed_mps) : 0.0;
}

void World::human_place(const Command& command, Completion done) {
  Object* object = find_object(command.object);
  if (object == nullptr) {
    finish_now(done, OpResult::failure("unknown object '" + command.object + "'"));
    return;
  }
  const std::string& target = command.target;
  if (target == object->name) {
    finish_now(done, OpResult::failure("an object cannot be put into itself"));
    return;
  }
  const Object* container = find_object(target);
  if (container != nullptr && !container->container_size) {
    finish_now(done, OpResult::failure(target + " is not a container"));
    return;
  }
  if (container == nullptr && find_team(target) == nullptr && find_robot(target) == nullptr && find_place(target) == nullptr) {
    finish_now(done, OpResult::failure("unknown target '" + target + "'"));
    return;
  }
  for (Robot& robot : robots_) {
    if (robot.holding == object->name) robot.holding.clear();
  }
  object->support = target;
  if (const Place* place = find_place(target)) object->position = place->position;
  // Onto a team or robot that carries a box: into the box.
  if (container == nullptr) {
    for (const Object& box : objects_) {
      if (box.container_size && box.support == target && box.name != object->name) object->support = box.name;
    }
  }
  update_carried();
  notes_.push_back("a person put " + object->name + " on " + target + " (t=" + format_m(sim_time_) + " s)");
  finish_now(done, OpResult::success());
}

void World::set_posture(Robot& robot, const Command& command, Completion done) {
  if (!robot.params.has_posture) {
    finish_now(done, OpResult::failure(robot.name + " has no posture to change (only quadrupeds sit and stand, " +
                                       "only drones take off and land)"));
    return;
  }
  const auto& postures = robot.params.postures;
  if (std::find(postures.begin(), postures.end(), command.posture) == postures.end()) {
    finish_now(done, OpResult::failure("posture must be " + postures[0] + " or " + postures[1] + ", not '" +
                                       command.posture + "'"));
    return;
  }
  if (robot.activity == Activity::kMoving) {
    finish_now(done, OpResult::failure(robot.name + " is moving; halt it before it changes posture"));
    return;
  }
  if (robot.activity != Activity::kNone) {
    finish_now(done, OpResult::failure(busy_description(robot)));
    return;
  }
  if (robot.posture == command.posture) {
    finish_now(done, OpResult::success());
    return;
  }
  robot.activity = Activity::kPosture;
  robot.done = std::move(done);
  robot.next_posture = command.posture;
  if (command.posture == "sitting") robot.remaining_s = robot.params.sit_time_s;
  else if (command.posture == "standing") robot.remaining_s = robot.params.stand_time_s;
  else if (command.posture == "flying") robot.remaining_s = robot.params.take_off_time_s;
  else robot.remaining_s = robot.params.land_time_s;
}

void World::pick(Robot& robot, const Command& command, Completion done) {
  if (robot.activity != Activity::kNone) {
    finish_now(done, OpResult::failure(busy_description(robot)));
    return;
  }
  if (auto problem = pick_problem(robot, command.object)) {
    finish_now(done, OpResult::failure(*problem));
    return;
  }
  robot.activity = Activity::kPick;
  robot.done = std::move(done);
  robot.object = command.object;
  robot.remaining_s = robot.params.pick_time_s;
}

void World::place_on(Robot& robot, const Command& command, Completion done) {
  if (robot.activity != Activity::kNone) {
    finish_now(done, OpResult::failure(busy_description(robot)));
    return;
  }
  // A robot without an arm leaves what rides on its own carrier on the floor
  // in front of it (a quadruped dropping off a first-aid kit).
  if (Object* carried = find_object(command.object);
      carried != nullptr && carried->support == robot.name && command.target == "floor" && robot.holding != carried->name) {
    carried->support = "floor";
    carried->position = robot.position + heading(robot.theta) * kPutDownAhead;
    carried->z = 0.0;
    finish_now(done, OpResult::success());
    return;
  }
  if (auto problem = place_problem(robot, command.object, command.target)) {
    finish_now(done, OpResult::failure(*problem));
    return;
  }
  robot.activity = Activity::kPlace;
  robot.done = std::move(done);
  robot.object = command.object;
  robot.place_target = command.target;
  robot.remaining_s = robot.params.place_time_s;
}

void World::push(Robot& robot, const Command& command, Completion done) {
  if (!std::isfinite(command.x) || !std::isfinite(command.y)) {
    finish_now(done, OpResult::failure("push target must be finite numbers"));
    return;
  }
  if (robot.activity != Activity::kNone) {
    finish_now(done, OpResult::failure(busy_description(robot)));
    return;
  }
  const Eigen::Vector2d target{command.x, command.y};
  if (auto problem = push_problem(robot, command.object, target)) {
    finish_now(done, OpResult::failure(*problem));
    return;
  }
  robot.activity = Activity::kPush;
  robot.done = std::move(done);
  robot.object = command.object;
  robot.target = target;
  for (Disruption& disruption : disruptions_) {
    if (disruption.fired || disruption.spec.action != "deflect" || disruption.spec.object != command.object) continue;
    robot.target += Eigen::Vector2d{disruption.spec.offset[0], disruption.spec.offset[1]};
    disruption.fired = true;
    fired_.push_back(disruption.spec.id);
    notes_.push_back("disruption " + disruption.spec.id + ": the push of " + command.object + " is deflected to " +
                     point_text(robot.target) + " (t=" + format_m(sim_time_) + " s)");
    break;
  }
}

std::optional<std::string> World::push_problem(const Robot& robot, const std::string& object_name,
                                               const Eigen::Vector2d& target) const {
  if (!robot.params.has_arm) return robot.name + " has no arm to push with";
  const Object* object = find_object(object_name);
  if (object == nullptr) return "unknown object '" + object_name + "'";
  if (!robot.holding.empty()) return robot.name + " is holding " + robot.holding + "; it must place it first";
  if (object->support != "floor" && find_place(object->support) == nullptr) {
    return object_name + " is not on the floor (it is on " + object->support + "); only a floor object can be pushed";
  }
  const double reach = robot.params.arm_reach_m + kPushMargin;
  const double distance = (object->position - robot.position).norm();
  if (distance > reach + kEpsilon) {
    return object_name + " is " + format_m(distance) + " m away; " + robot.name + "'s arm reaches " +
           format_m(robot.params.arm_reach_m) + " m";
  }
  const double target_distance = (target - robot.position).norm();
  if (target_distance > reach + kEpsilon) {
    return "the push target " + point_text(target) + " is " + format_m(target_distance) + " m from " + robot.name +
           "; its arm can push only within " + format_m(reach) + " m";
  }
  return std::nullopt;
}

void World::step_push(Robot& robot, double dt) {
  Object* object = find_object(robot.object);
  if (object == nullptr || object->support == "held:" + robot.name) {
    finish(robot, OpResult::failure("the pushed object is gone"));
    return;
  }
  if (object->support != "floor" && find_place(object->support) == nullptr) {
    finish(robot, OpResult::failure(robot.object + " is no longer on the floor (it is on " + object->support + ")"));
    return;
  }
  const Eigen::Vector2d delta = robot.target - object->position;
  const double distance = delta.norm();
  const double advance = std::min(robot.params.push_speed_mps * dt, distance);
  if (distance > kEpsilon) object->position += delta / distance * advance;
  object->support = "floor";
  if (distance - advance <= kEpsilon) {
    // Pushed off its support: it drops into a box under it, or onto the floor.
    if (const Object* box = container_at(object->position, object->name)) object->support = box->name;
    update_carried();
    finish(robot, OpResult::success());
  }
}

OpResult World::look(const Robot& robot) const {
  OpResult result;
  const double range = robot.params.camera_range_m;
  if (range <= 0.0) return result;
  for (const Entity& entity : entities()) {
    if (entity.name == robot.name || entity.support == "held:" + robot.name) continue;
    if ((Eigen::Vector2d{entity.x, entity.y} - robot.position).norm() <= range) result.seen.push_back(entity);
  }
  return result;
}

std::optional<std::string> World::pick_problem(const Robot& robot, const std::string& object_name) const {
  if (!robot.params.has_arm) return robot.name + " has no arm";
  const Object* object = find_object(object_name);
  if (object == nullptr) return "unknown object '" + object_name + "'";
  if (!robot.holding.empty()) {
    return robot.name + " is already holding " + robot.holding + "; it must place it first";
  }
  if (object->support.rfind("held:", 0) == 0) return object_name + " is held by " + object->support.substr(5);
  if (const Robot* carrier = find_robot(object->support)) {
    // Taken off a carrier: the carrier must be within reach, still, and low enough.
    const double reach = robot.params.arm_reach_m + kCarrierReachMargin;
    const double distance = (carrier->position - robot.position).norm();
    if (distance > reach + kEpsilon) {
      return object_name + " is on " + carrier->name + ", " + format_m(distance) + " m away; " + robot.name +
             " must be within " + format_m(reach) + " m to reach its carrier";
    }
    if (carrier->activity == Activity::kMoving) return carrier->name + " is moving; it must stop before it can be unloaded";
    const double height = carrier_height(*carrier);
    if (height > robot.params.arm_max_height_m + kEpsilon) {
      return carrier->name + "'s carrier is " + format_m(height) + " m high; " + robot.name + "'s arm reaches " +
             format_m(robot.params.arm_max_height_m) + " m: it must sit";
    }
    return std::nullopt;
  }
  const double distance = (object->position - robot.position).norm();
  if (distance > robot.params.arm_reach_m + kEpsilon) {
    return object_name + " is " + format_m(distance) + " m away; " + robot.name + "'s arm reaches " +
           format_m(robot.params.arm_reach_m) + " m";
  }
  return std::nullopt;
}

std::optional<std::string> World::place_problem(const Robot& robot, const std::string& object_name,
                                                const std::string& target) const {
  if (!robot.params.has_arm) return robot.name + " has no arm";
  if (find_object(object_name) == nullptr) return "unknown object '" + object_name + "'";
  if (robot.holding != object_name) {
    return robot.name + " is not holding " + object_name +
           (robot.holding.empty() ? " (its hand is empty)" : " (it holds " + robot.holding + ")");
  }
  const double reach = robot.params.arm_reach_m + kCarrierReachMargin;
  if (target == "floor" || target.empty()) return std::nullopt;
  if (const Robot* other = find_robot(target)) {
    if (other == &robot) return robot.name + " cannot place " + object_name + " on itself";
    if (!other->params.has_carrier) return target + " has no carrier to place " + object_name + " on";
    const double distance = (other->position - robot.position).norm();
    if (distance > reach + kEpsilon) {
      return target + " is " + format_m(distance) + " m away; " + robot.name + " must be within " + format_m(reach) +
             " m to reach its carrier";
    }
    if (other->activity == Activity::kMoving) return target + " is moving; it must stop before it can be loaded";
    const double height = carrier_height(*other);
    if (height > robot.params.arm_max_height_m + kEpsilon) {
      return target + "'s carrier is " + format_m(height) + " m high while " +
             (other->posture.empty() ? std::string("standing") : other->posture) + "; " + robot.name +
             "'s arm reaches " + format_m(robot.params.arm_max_height_m) + " m: it must sit";
    }
    return std::nullopt;
  }
  if (const Place* place = find_place(target)) {
    const double distance = (place->position - robot.position).norm();
    if (distance > reach + kEpsilon) {
      return target + " is " + format_m(distance) + " m away; " + robot.name + " must be within " + format_m(reach) +
             " m to put something down there";
    }
    return std::nullopt;
  }
  return "unknown target '" + target + "': not a robot, place or 'floor'";
}

// ---------------------------------------------------------------------------
// Time

void World::step(double dt) {
  sim_time_ += dt;
  for (Robot& robot : robots_) {
    if (robot.activity == Activity::kMoving) {
      const Eigen::Vector2d delta = robot.target - robot.position;
      const double distance = delta.norm();
      const double remaining = distance - robot.stop_distance;
      if (distance > kEpsilon && !robot.params.holonomic) robot.theta = std::atan2(delta.y(), delta.x());
      const double speed = robot.speed_limit > 0.0 ? std::min(robot.speed_limit, robot.params.speed_mps) : robot.params.speed_mps;
      const double advance = std::min(speed * dt, std::max(0.0, remaining));
      if (distance > kEpsilon) robot.position += delta / distance * advance;
      if (remaining - advance <= kEpsilon) finish(robot, OpResult::success());
    } else if (robot.activity == Activity::kPush) {
      step_push(robot, dt);
    } else if (robot.activity != Activity::kNone) {
      robot.remaining_s -= dt;
      if (robot.remaining_s <= kEpsilon) complete_timed(robot);
    }
  }
  update_teams();
  update_carried();
  check_disruptions();
}

void World::complete_timed(Robot& robot) {
  switch (robot.activity) {
    case Activity::kPosture:
      robot.posture = robot.next_posture;
      update_carried();
      finish(robot, OpResult::success());
      return;
    case Activity::kPick: {
      if (auto problem = pick_problem(robot, robot.object)) {
        finish(robot, OpResult::failure(*problem));
        return;
      }
      Object* object = find_object(robot.object);
      object->support = "held:" + robot.name;
      robot.holding = robot.object;
      update_carried();
      finish(robot, OpResult::success());
      return;
    }
    case Activity::kPlace: {
      if (auto problem = place_problem(robot, robot.object, robot.place_target)) {
        finish(robot, OpResult::failure(*problem));
        return;
      }
      Object* object = find_object(robot.object);
      robot.holding.clear();
      if (find_robot(robot.place_target) != nullptr) {
        object->support = robot.place_target;
      } else {
        object->support = robot.place_target.empty() ? "floor" : robot.place_target;
        object->position = robot.position + heading(robot.theta) * kPutDownAhead;
        object->z = 0.0;
      }
      update_carried();
      finish(robot, OpResult::success());
      return;
    }
    case Activity::kNone:
    case Activity::kMoving:
    case Activity::kPush:
      return;
  }
}

void World::update_teams() {
  for (Team& team : teams_) {
    const Robot* leader = find_robot(team.leader);
    if (leader == nullptr) continue;
    team.theta = leader->theta;
    const Eigen::Rotation2Dd frame(team.theta);
    // The load rests on every member: its centre is the mean of what each slot implies.
    Eigen::Vector2d sum{0.0, 0.0};
    for (const auto& [name, offset] : team.members) {
      if (const Robot* member = find_robot(name)) sum += member->position - frame * offset;
    }
    team.centre = sum / static_cast<double>(team.members.size());
    double worst = 0.0;
    std::string culprit;
    for (const auto& [name, offset] : team.members) {
      const Robot* member = find_robot(name);
      if (member == nullptr) continue;
      const double off = (member->position - (team.centre + frame * offset)).norm();
      if (off > worst) {
        worst = off;
        culprit = name;
      }
    }
    if (worst <= team.break_distance) continue;
    for (Object& object : objects_) {
      if (object.support != team.name) continue;
      object.support = "floor";
      object.position = team.centre;
      object.z = 0.0;
      notes_.push_back("the formation " + team.name + " broke (" + culprit + " " + format_m(worst) +
                       " m off its slot): " + object.name + " fell to the floor at " + point_text(team.centre) +
                       " (t=" + format_m(sim_time_) + " s)");
    }
  }
}

const World::Object* World::container_at(const Eigen::Vector2d& point, const std::string& except) const {
  for (const Object& box : objects_) {
    if (!box.container_size || box.name == except) continue;
    const Team* team = find_team(box.support);
    const Robot* carrier = find_robot(box.support);
    const double theta = team != nullptr ? team->theta : carrier != nullptr ? carrier->theta : 0.0;
    const Eigen::Vector2d local = Eigen::Rotation2Dd(-theta) * (point - box.position);
    if (std::abs(local.x()) <= box.container_size->x() / 2.0 + kEpsilon &&
        std::abs(local.y()) <= box.container_size->y() / 2.0 + kEpsilon) {
      return &box;
    }
  }
  return nullptr;
}

const World::Team* World::find_team(const std::string& team_name) const {
  for (const Team& team : teams_) {
    if (team.name == team_name) return &team;
  }
  return nullptr;
}

void World::update_carried() {
  // Containers first, so what lies in them follows them in the same update.
  std::vector<Object*> order;
  for (Object& object : objects_) {
    if (object.container_size) order.push_back(&object);
  }
  for (Object& object : objects_) {
    if (!object.container_size) order.push_back(&object);
  }
  for (Object* load : order) {
    Object& object = *load;
    if (const Team* team = find_team(object.support)) {
      object.position = team->centre;
      object.z = team->carrier_height;
    } else if (const Object* box = find_object(object.support); box != nullptr && box != &object) {
      object.position = box->position;
      object.z = box->z + 0.02;
    } else if (const Robot* carrier = find_robot(object.support)) {
      object.position = carrier->position;
      object.z = carrier_height(*carrier);
    } else if (object.support.rfind("held:", 0) == 0) {
      if (const Robot* holder = find_robot(object.support.substr(5))) {
        object.position = holder->position + heading(holder->theta) * kHeldAhead;
        object.z = kHeldHeight;
      }
    } else {
      object.z = 0.0;
    }
  }
}

void World::check_disruptions() {
  for (Disruption& disruption : disruptions_) {
    if (disruption.fired || disruption.spec.action != "drop") continue;
    Object* object = find_object(disruption.spec.object);
    if (object == nullptr) continue;
    const std::string carrier_name = disruption.spec.robot.empty() ? object->support : disruption.spec.robot;
    const Robot* carrier = find_robot(carrier_name);
    if (carrier == nullptr) continue;
    bool triggered = false;
    if (!disruption.spec.robot.empty() && disruption.spec.distance_from_start_m > 0.0) {
      triggered = (carrier->position - carrier->start).norm() >= disruption.spec.distance_from_start_m - kEpsilon;
    }
    if (disruption.spec.after_s > 0.0 && sim_time_ >= disruption.spec.after_s - kEpsilon) triggered = true;
    if (!triggered || object->support != carrier->name) continue;
    object->support = "floor";
    object->position = carrier->position - heading(carrier->theta) * kDropBehind;
    object->z = 0.0;
    disruption.fired = true;
    fired_.push_back(disruption.spec.id);
    notes_.push_back("disruption " + disruption.spec.id + ": " + object->name + " fell from " + carrier->name +
                     " onto the floor at " + point_text(object->position) + " (t=" + format_m(sim_time_) + " s)");
  }
}

// ---------------------------------------------------------------------------
// Completion bookkeeping

void World::finish(Robot& robot, OpResult result) {
  Completion done = std::move(robot.done);
  robot.done = nullptr;
  robot.activity = Activity::kNone;
  robot.remaining_s = 0.0;
  robot.object.clear();
  robot.place_target.clear();
  robot.next_posture.clear();
  finish_now(done, std::move(result));
}

void World::finish_now(const Completion& done, OpResult result) {
  if (done) finished_.emplace_back(done, std::move(result));
}

std::vector<std::pair<Completion, OpResult>> World::take_finished() {
  std::vector<std::pair<Completion, OpResult>> out;
  out.swap(finished_);
  return out;
}

void World::abort_all(const std::string& reason) {
  for (Robot& robot : robots_) {
    if (robot.activity != Activity::kNone) finish(robot, OpResult::failure(reason));
  }
}

std::vector<std::string> World::take_notes() {
  std::vector<std::string> out;
  out.swap(notes_);
  return out;
}

// ---------------------------------------------------------------------------
// Queries

bool World::any_activity() const {
  for (const Robot& robot : robots_) {
    if (robot.activity != Activity::kNone) return true;
  }
  return false;
}

std::optional<double> World::next_timed_disruption() const {
  std::optional<double> next;
  for (const Disruption& disruption : disruptions_) {
    if (disruption.fired || disruption.spec.action != "drop" || !(disruption.spec.after_s > 0.0)) continue;
    if (!next || disruption.spec.after_s < *next) next = disruption.spec.after_s;
  }
  return next;
}

std::vector<Entity> World::entities() const {
  std::vector<Entity> out;
  out.reserve(robots_.size() + objects_.size() + places_.size());
  for (const Robot& robot : robots_) {
    out.push_back(Entity{robot.name, "robot", robot.position.x(), robot.position.y(), altitude(robot), robot.theta,
                         robot.posture == "flying" ? "air" : "floor", robot.posture,
                         robot.activity == Activity::kMoving});
  }
  for (const Object& object : objects_) {
    bool pushed = false;
    for (const Robot& robot : robots_) pushed = pushed || (robot.activity == Activity::kPush && robot.object == object.name);
    out.push_back(Entity{object.name, "object", object.position.x(), object.position.y(), object.z, 0.0,
                         object.support, "", pushed});
  }
  for (const Place& place : places_) {
    out.push_back(Entity{place.name, "place", place.position.x(), place.position.y(), 0.0, 0.0, "floor", "", false});
  }
  for (const Team& team : teams_) {
    bool moving = false;
    for (const auto& [name, offset] : team.members) {
      const Robot* member = find_robot(name);
      moving = moving || (member != nullptr && member->activity == Activity::kMoving);
    }
    out.push_back(Entity{team.name, "team", team.centre.x(), team.centre.y(), team.carrier_height, team.theta, "floor", "", moving});
  }
  return out;
}

std::optional<Entity> World::entity(const std::string& entity_name) const {
  for (const Entity& e : entities()) {
    if (e.name == entity_name) return e;
  }
  return std::nullopt;
}

std::string World::busy_description(const Robot& robot) const {
  switch (robot.activity) {
    case Activity::kMoving:
      return robot.name + " is moving";
    case Activity::kPosture:
      if (robot.next_posture == "flying") return robot.name + " is taking off";
      if (robot.next_posture == "landed") return robot.name + " is landing";
      return robot.name + (robot.next_posture == "sitting" ? " is sitting down" : " is standing up");
    case Activity::kPick:
      return robot.name + " is picking " + robot.object;
    case Activity::kPlace:
      return robot.name + " is placing " + robot.object;
    case Activity::kPush:
      return robot.name + " is pushing " + robot.object;
    case Activity::kNone:
      break;
  }
  return robot.name + " is idle";
}

double World::altitude(const Robot& robot) const {
  if (!robot.params.can_fly) return 0.0;
  const double full = robot.params.cruise_altitude_m;
  if (robot.activity == Activity::kPosture) {  // climbing or descending linearly
    const double total = robot.next_posture == "flying" ? robot.params.take_off_time_s : robot.params.land_time_s;
    const double done = total > 0.0 ? std::clamp(1.0 - robot.remaining_s / total, 0.0, 1.0) : 1.0;
    return robot.next_posture == "flying" ? full * done : full * (1.0 - done);
  }
  return robot.posture == "flying" ? full : 0.0;
}

double World::carrier_height(const Robot& robot) const {
  return robot.posture == "sitting" ? robot.params.carrier_height_sitting_m : robot.params.carrier_height_standing_m;
}

World::Robot* World::find_robot(const std::string& robot_name) {
  for (Robot& robot : robots_) {
    if (robot.name == robot_name) return &robot;
  }
  return nullptr;
}
const World::Robot* World::find_robot(const std::string& robot_name) const {
  for (const Robot& robot : robots_) {
    if (robot.name == robot_name) return &robot;
  }
  return nullptr;
}
World::Object* World::find_object(const std::string& object_name) {
  for (Object& object : objects_) {
    if (object.name == object_name) return &object;
  }
  return nullptr;
}
const World::Object* World::find_object(const std::string& object_name) const {
  for (const Object& object : objects_) {
    if (object.name == object_name) return &object;
  }
  return nullptr;
}
const World::Place* World::find_place(const std::string& place_name) const {
  for (const Place& place : places_) {
    if (place.name == place_name) return &place;
  }
  return nullptr;
}

}  // namespace comuros::world

namespace comuros::world {

World::Snapshot World::snapshot() const {
  Snapshot out;
  out.world = name_;
  out.sim_time = sim_time_;
  for (const Entity& entity : entities()) {
    if (entity.kind == "robot" || entity.kind == "object") out.entities.push_back(entity);
  }
  out.fired = fired_;
  return out;
}

Status World::restore(const Snapshot& snapshot) {
  if (snapshot.world != name_) {
    return make_error(ErrorCode::kInvalidArgument, "the world snapshot is of world '" + snapshot.world +
                                                       "', this simulation runs '" + name_ + "'");
  }
  sim_time_ = snapshot.sim_time;
  for (Robot& robot : robots_) robot.holding.clear();
  for (const Entity& entity : snapshot.entities) {
    if (Robot* robot = entity.kind == "robot" ? find_robot(entity.name) : nullptr) {
      robot->position = {entity.x, entity.y};
      robot->theta = entity.theta;
      if (!robot->posture.empty() && !entity.posture.empty()) robot->posture = entity.posture;
      robot->activity = Activity::kNone;
    } else if (Object* object = entity.kind == "object" ? find_object(entity.name) : nullptr) {
      object->position = {entity.x, entity.y};
      object->z = entity.z;
      object->support = entity.support;
    }
  }
  for (const Object& object : objects_) {
    if (object.support.rfind("held:", 0) != 0) continue;
    if (Robot* holder = find_robot(object.support.substr(5))) holder->holding = object.name;
  }
  fired_ = snapshot.fired;
  for (Disruption& disruption : disruptions_) {
    disruption.fired = std::find(fired_.begin(), fired_.end(), disruption.spec.id) != fired_.end();
  }
  update_teams();
  update_carried();
  return {};
}

}  // namespace comuros::world
