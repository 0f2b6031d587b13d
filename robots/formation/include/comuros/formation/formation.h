// Formation geometry and control for a team that carries a shared load.
//
// The formation frame has its origin at the centre (where the load rests) and
// the leader's heading; every member has a fixed slot offset in it. The leader
// drives its slot along the centre's path; each follower tracks its slot as
// the leader's pose implies it, with the leader's velocity fed forward so the
// slot error stays small while the formation moves.
#pragma once

#include <map>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "comuros/expected.h"
#include "comuros/scenario/scenario.h"

namespace comuros::formation {

struct Pose {
  Eigen::Vector2d position{0.0, 0.0};
  double theta = 0.0;
};

class Geometry {
 public:
  static Expected<Geometry> from(const scenario::TeamSpec& team);

  const std::string& team() const { return team_; }
  const std::string& leader() const { return leader_; }
  bool is_member(const std::string& robot) const { return slots_.count(robot) > 0; }
  const std::map<std::string, Eigen::Vector2d>& slots() const { return slots_; }

  // Where `robot`'s slot is for a formation centre and heading.
  Eigen::Vector2d slot_position(const std::string& robot, const Eigen::Vector2d& centre, double theta) const;
  // The centre a member's pose implies (the member exactly in its slot).
  Eigen::Vector2d centre_from(const std::string& robot, const Pose& member) const;
  // How far `robot` is from its slot around the centre the leader's pose implies.
  double slot_error(const std::string& robot, const Pose& member, const Pose& leader) const;

 private:
  std::string team_;
  std::string leader_;
  std::map<std::string, Eigen::Vector2d> slots_;
};

// Where the centre should end for a target: a point exactly; an entity
// `approach` metres short of it on the line from `from` (the load next to it).
Eigen::Vector2d centre_goal(const Eigen::Vector2d& from, const Eigen::Vector2d& target, bool target_is_point,
                            double approach);

// The leader's velocity from its last two poses (a first-order estimate).
class VelocityEstimate {
 public:
  void add(double time_s, const Eigen::Vector2d& position);
  Eigen::Vector2d velocity() const { return velocity_; }

 private:
  std::optional<std::pair<double, Eigen::Vector2d>> last_;
  Eigen::Vector2d velocity_{0.0, 0.0};
};

// A follower's next waypoint: its slot now, plus the slot's velocity over the
// lead time (feed-forward), and how far it is from the slot.
struct FollowerCommand {
  Eigen::Vector2d waypoint{0.0, 0.0};
  double error = 0.0;
};
FollowerCommand follow_slot(const Eigen::Vector2d& self, const Eigen::Vector2d& slot, const Eigen::Vector2d& slot_velocity,
                            double lead_time_s);

}  // namespace comuros::formation
