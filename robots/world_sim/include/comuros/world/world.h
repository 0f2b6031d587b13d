// The simulated world: robots, objects and places on a plane, advanced in
// fixed simulated steps. Pure C++ (Eigen), no DDS and no threads: the caller
// serialises access (comuros-world-sim holds one mutex around it).
//
// Operations (command()) finish either at once or during a later step(); in
// both cases their completion is queued and handed out by take_finished(), so
// the caller can answer requests outside its lock.
#pragma once

#include "comuros/expected.h"

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "comuros/scenario/scenario.h"

namespace comuros::world {

// What a robot type can do, read from its type definition's properties.
struct RobotParams {
  std::string type;
  double speed_mps = 0.5;
  bool has_posture = false;  // quadrupeds: standing | sitting; drones: landed | flying
  std::vector<std::string> postures;  // the two postures it can take: sitting, standing | landed, flying
  std::string resting_posture;        // the posture in which it cannot move: sitting | landed
  bool can_fly = false;               // drones: take off to cruise_altitude_m, fly, land
  double cruise_altitude_m = 0.0;
  double take_off_time_s = 2.0;
  double land_time_s = 2.0;
  bool fixed_base = false;            // a fixed arm: the base never moves
  bool holonomic = false;             // moves in any direction without turning
  double push_speed_mps = 0.2;        // how fast a pushed object slides
  bool has_carrier = false;
  double carrier_height_standing_m = 0.0;
  double carrier_height_sitting_m = 0.0;
  double sit_time_s = 1.5;
  double stand_time_s = 1.5;
  bool has_arm = false;
  double arm_reach_m = 0.0;
  double arm_max_height_m = 0.0;
  double pick_time_s = 2.0;
  double place_time_s = 2.0;
  double camera_range_m = 0.0;
  double approach_distance_m = 0.3;

  static RobotParams from_spec(const scenario::RobotSpec& spec);
};

// kPush: slide `object` over the floor to (x, y) with the arm (on DDS: WORLD_MOVE_TO with `object` set).
enum class Op { kMoveTo, kHalt, kSetPosture, kPick, kPlaceOn, kLook, kPush };

struct Command {
  std::string robot;
  Op op = Op::kHalt;
  double x = 0.0;
  double y = 0.0;
  double stop_distance = 0.0;
  double speed_mps = 0.0;  // kMoveTo: at most this fast (0: the robot's own speed)
  std::string object;
  std::string target;
  std::string posture;
};

// One entity as the world state shows it.
struct Entity {
  std::string name;
  std::string kind;     // robot | object | place
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double theta = 0.0;
  std::string support;  // objects: floor | <robot> (carrier) | held:<robot> | <place>
  std::string posture;  // robots with a posture: standing | sitting | landed | flying
  bool moving = false;  // robots: driving, walking or flying; objects: being pushed
};

struct OpResult {
  bool ok = true;
  std::string error;
  std::vector<Entity> seen;  // LOOK only

  static OpResult success() { return {}; }
  static OpResult failure(std::string why) { return {false, std::move(why), {}}; }
};

using Completion = std::function<void(const OpResult&)>;

// Distance a carrier can be from an arm robot beyond its reach (half a quadruped's length).
inline constexpr double kCarrierReachMargin = 0.35;
// How far behind its robot a dropped object lands.
inline constexpr double kDropBehind = 0.25;
// Where a placed object lands in front of the robot that puts it down.
inline constexpr double kPutDownAhead = 0.3;
// How far beyond its reach an arm can slide an object it pushes (the object's own size).
inline constexpr double kPushMargin = 0.1;

class World {
 public:
  explicit World(const scenario::Scenario& scenario);

  const std::string& name() const { return name_; }
  double sim_time() const { return sim_time_; }

  // Starts an operation; `done` is queued exactly once (see take_finished()).
  void command(const Command& command, Completion done);
  // Advances the simulation by dt simulated seconds.
  void step(double dt);
  // Completions of operations that ended since the last call, with their results.
  std::vector<std::pair<Completion, OpResult>> take_finished();
  // Ends every running operation with `reason` (e.g. at shutdown).
  void abort_all(const std::string& reason);
  // True while some robot is moving, changing posture, picking, placing or pushing.
  bool any_activity() const;
  // The earliest simulated time at which an unfired timed disruption (a drop
  // `after_s`) can fire, if any: an idle world must step by then.
  std::optional<double> next_timed_disruption() const;

  std::vector<Entity> entities() const;
  std::optional<Entity> entity(const std::string& name) const;
  // Human-readable notes of what happened on its own (disruptions); drained.
  std::vector<std::string> take_notes();
  // Ids of the disruptions that have fired so far.
  const std::vector<std::string>& fired_disruptions() const { return fired_; }

  // What a restarted world simulation needs to continue where it was: every
  // entity, the simulated time and the disruptions that have fired (so none
  // fires twice). Running operations are not part of it: their requesters
  // re-send them to the restarted world (request_reply.h).
  struct Snapshot {
    std::string world;
    double sim_time = 0.0;
    std::vector<Entity> entities;
    std::vector<std::string> fired;
  };
  Snapshot snapshot() const;
  // Puts robots and objects where the snapshot has them; entities the
  // scenario does not have are ignored. Error: the snapshot is of another world.
  Status restore(const Snapshot& snapshot);

 private:
  enum class Activity { kNone, kMoving, kPosture, kPick, kPlace, kPush };

  struct Robot {
    std::string name;
    RobotParams params;
    Eigen::Vector2d position{0.0, 0.0};
    double theta = 0.0;
    Eigen::Vector2d start{0.0, 0.0};
    std::string posture;  // "" for robots without one
    std::string holding;  // "" = hand empty
    Activity activity = Activity::kNone;
    Completion done;      // of the running activity
    // kMoving
    Eigen::Vector2d target{0.0, 0.0};
    double stop_distance = 0.0;
    // timed activities
    double remaining_s = 0.0;
    std::string next_posture;
    std::string object;
    std::string place_target;
    double speed_limit = 0.0;  // kMoving: 0 = params.speed_mps
  };

  struct Object {
    std::string name;
    Eigen::Vector2d position{0.0, 0.0};
    double z = 0.0;
    std::string support = "floor";
    std::optional<Eigen::Vector2d> container_size;  // an open box: what lands inside its footprint stays in it
    double container_height = 0.0;
  };

  // A formation team: the load rests on all members at the formation centre.
  struct Team {
    std::string name;
    std::vector<std::pair<std::string, Eigen::Vector2d>> members;  // robot, slot offset (formation frame)
    std::string leader;
    double carrier_height = 0.2;
    double break_distance = 0.3;  // a member this far off its slot: the load falls
    Eigen::Vector2d centre{0.0, 0.0};
    double theta = 0.0;
  };

  struct Place {
    std::string name;
    Eigen::Vector2d position{0.0, 0.0};
  };

  struct Disruption {
    scenario::DisruptionSpec spec;
    bool fired = false;
  };

  void finish(Robot& robot, OpResult result);
  void finish_now(const Completion& done, OpResult result);
  void move_to(Robot& robot, const Command& command, Completion done);
  void set_posture(Robot& robot, const Command& command, Completion done);
  void pick(Robot& robot, const Command& command, Completion done);
  void place_on(Robot& robot, const Command& command, Completion done);
  void push(Robot& robot, const Command& command, Completion done);
  std::optional<std::string> push_problem(const Robot& robot, const std::string& object,
                                          const Eigen::Vector2d& target) const;
  void step_push(Robot& robot, double dt);
  OpResult look(const Robot& robot) const;
  std::optional<std::string> pick_problem(const Robot& robot, const std::string& object) const;
  std::optional<std::string> place_problem(const Robot& robot, const std::string& object,
                                           const std::string& target) const;
  void complete_timed(Robot& robot);
  void update_carried();
  void update_teams();
  // The container object whose footprint holds `point` (not `except`), or nullptr.
  const Object* container_at(const Eigen::Vector2d& point, const std::string& except) const;
  // A person's action in the simulation (robot "human"): puts an object on a
  // place, robot, team or into a container, wherever it is.
  void human_place(const Command& command, Completion done);
  const Team* find_team(const std::string& name) const;
  void check_disruptions();
  std::string busy_description(const Robot& robot) const;
  double carrier_height(const Robot& robot) const;
  double altitude(const Robot& robot) const;

  Robot* find_robot(const std::string& name);
  const Robot* find_robot(const std::string& name) const;
  Object* find_object(const std::string& name);
  const Object* find_object(const std::string& name) const;
  const Place* find_place(const std::string& name) const;

  std::string name_;
  double sim_time_ = 0.0;
  std::vector<Robot> robots_;
  std::vector<Object> objects_;
  std::vector<Place> places_;
  std::vector<Team> teams_;
  std::vector<Disruption> disruptions_;
  std::vector<std::pair<Completion, OpResult>> finished_;
  std::vector<std::string> notes_;
  std::vector<std::string> fired_;
};

// "1.25" style formatting used in messages.
std::string format_m(double value);

}  // namespace comuros::world
