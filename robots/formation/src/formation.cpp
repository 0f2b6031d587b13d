#include "comuros/formation/formation.h"

#include <Eigen/Geometry>

namespace comuros::formation {

Expected<Geometry> Geometry::from(const scenario::TeamSpec& team) {
  Geometry g;
  g.team_ = team.name;
  g.leader_ = team.leader;
  for (const scenario::TeamMember& member : team.members) {
    g.slots_[member.robot] = Eigen::Vector2d{member.offset[0], member.offset[1]};
  }
  if (g.slots_.count(g.leader_) == 0) {
    return make_error(ErrorCode::kInvalidArgument, "team " + team.name + ": leader " + team.leader + " is not a member");
  }
  return g;
}

Eigen::Vector2d Geometry::slot_position(const std::string& robot, const Eigen::Vector2d& centre, double theta) const {
  return centre + Eigen::Rotation2Dd(theta) * slots_.at(robot);
}

Eigen::Vector2d Geometry::centre_from(const std::string& robot, const Pose& member) const {
  return member.position - Eigen::Rotation2Dd(member.theta) * slots_.at(robot);
}

double Geometry::slot_error(const std::string& robot, const Pose& member, const Pose& leader) const {
  const Eigen::Vector2d centre = centre_from(leader_, leader);
  return (member.position - slot_position(robot, centre, leader.theta)).norm();
}

Eigen::Vector2d centre_goal(const Eigen::Vector2d& from, const Eigen::Vector2d& target, bool target_is_point,
                            double approach) {
  if (target_is_point) return target;
  const Eigen::Vector2d delta = target - from;
  const double distance = delta.norm();
  if (distance <= approach || distance < 1e-9) return from;  // already next to it
  return target - delta / distance * approach;
}

void VelocityEstimate::add(double time_s, const Eigen::Vector2d& position) {
  if (last_ && time_s > last_->first) velocity_ = (position - last_->second) / (time_s - last_->first);
  if (!last_ || time_s > last_->first) last_ = std::make_pair(time_s, position);
}

FollowerCommand follow_slot(const Eigen::Vector2d& self, const Eigen::Vector2d& slot, const Eigen::Vector2d& slot_velocity,
                            double lead_time_s) {
  FollowerCommand out;
  out.error = (slot - self).norm();
  out.waypoint = slot + slot_velocity * lead_time_s;
  return out;
}

}  // namespace comuros::formation
