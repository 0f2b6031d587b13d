// Formation motion of a team member and an arm's push into a carried box.
//
// Protocol (comuros/formation/state, one state per member): the leader
// announces a motion (its goal id and the centre's goal) and waits until every
// follower has answered "ready" in its slot; then it drives its own slot along
// the centre's path at the team's speed ("moving") and reports "arrived".
// Followers track their slots from the leader's pose, its velocity fed
// forward, and end when the leader has arrived and they are in their slots.
// The leader never moves before all followers are engaged, so a member whose
// program starts late (an LLM writing it) does not break the formation.
#include <cmath>

#include <spdlog/spdlog.h>

#include "comuros/clock.h"
#include "comuros/driver_sim/driver.h"
#include "comuros/perception/observer.h"
#include "comuros/text.h"
#include "number_text.h"

namespace comuros::driver_sim {

namespace {

constexpr double kLeadTimeS = 0.3;        // feed-forward horizon of a follower
constexpr double kSameGoalM = 0.3;        // two centre goals closer than this are the same motion
constexpr double kHopM = 0.1;             // the leader advances this far between checks of its followers
using namespace std::chrono_literals;

formation::Pose pose_of(const EntityState& entity) { return {{entity.x(), entity.y()}, entity.theta()}; }

double team_property(const scenario::TeamSpec& team, const char* key, double fallback) {
  const nlohmann::json properties = team.type_definition.value("properties", nlohmann::json::object());
  auto found = properties.find(key);
  return found != properties.end() && found->is_number() ? found->get<double>() : fallback;
}

// True when `object` rests on the team: on it, or in a container that is.
bool rides_on(const WorldState& world, const std::string& object, const std::string& team) {
  const EntityState* item = find_entity(world, object);
  if (item == nullptr) return false;
  if (item->support() == team) return true;
  const EntityState* under = find_entity(world, item->support());
  return under != nullptr && under->kind() == "object" && under->support() == team;
}

}  // namespace

void Driver::attach_formation(FormationPort& port) { formation_ = &port; }
void Driver::attach_camera(perception::Observer observer) { camera_.emplace(std::move(observer)); }
void Driver::set_event_sink(EventSink sink) { events_ = std::move(sink); }
void Driver::attach_vision(VisionPort& port) { vision_ = &port; }

void Driver::publish_formation(const std::string& phase, const std::string& motion_id, double cx, double cy) {
  if (formation_ == nullptr || team_ == nullptr) return;
  FormationState state;
  state.team(team_->name);
  state.robot(robot_);
  state.motion_id(motion_id);
  state.phase(phase);
  state.centre_x(cx);
  state.centre_y(cy);
  state.stamp(wall_now_s());
  formation_->update(state);  // our own view at once, whatever the transport echoes
  formation_->publish(state);
}

DriverResult Driver::formation_move(const Target& target, const std::string& object, const std::string& goal_id) {
  if (team_ == nullptr || !geometry_) {
    return result(DRIVER_REJECTED, robot_ + " is not a member of a formation team in this scenario");
  }
  if (formation_ == nullptr) return result(DRIVER_FAILED, robot_ + "'s driver has no formation channel");
  if (robot_ == team_->leader) return lead_formation(target, object, goal_id);
  return follow_formation(target);
}

DriverResult Driver::lead_formation(const Target& target, const std::string& object, const std::string& goal_id) {
  auto world_state = state();
  if (!world_state) return result(DRIVER_FAILED, "no world state received yet");
  // What was just put in (by a person, say) shows in the next world states.
  for (int fresher = 0; !object.empty() && !rides_on(*world_state, object, team_->name) && fresher < 3; ++fresher) {
    auto next = port_.wait_newer(world_state->sim_time(), 2000ms);
    if (!next) break;
    world_state = next;
  }
  const EntityState* team = find_entity(*world_state, team_->name);
  const EntityState* self = find_entity(*world_state, robot_);
  if (team == nullptr || self == nullptr) return result(DRIVER_FAILED, "the world does not show " + team_->name);
  if (!object.empty() && !rides_on(*world_state, object, team_->name)) {
    return result(DRIVER_FAILED, object + " is not in " + team_->name + "'s box");
  }
  auto goal_point = locate(target);
  if (!goal_point) return result(DRIVER_REJECTED, goal_point.error().message);
  const double approach = team_property(*team_, "approach_distance_m", 0.5);
  const double speed = team_property(*team_, "speed_mps", 0.4);
  const double join_timeout = team_property(*team_, "join_timeout_s", 30.0);
  const Eigen::Vector2d centre_goal = formation::centre_goal(
      {team->x(), team->y()}, {goal_point->first, goal_point->second}, target.is_point, approach);
  const std::string label = "leading " + team_->name + " to " + target.text();

  // 1. Announce, and wait until every follower is in its slot for this motion.
  publish_formation("announce", goal_id, centre_goal.x(), centre_goal.y());
  set_progress([label] { return std::make_pair(0.0, label + ": waiting for the team to take its slots"); });
  double waited_from = world_state->sim_time();
  double last = waited_from;
  while (true) {
    if (cancel_requested()) {
      publish_formation("aborted", goal_id, centre_goal.x(), centre_goal.y());
      return cancelled_result();
    }
    std::vector<std::string> missing;
    for (const auto& [member, slot] : geometry_->slots()) {
      if (member == robot_) continue;
      auto answer = formation_->latest(team_->name, member);
      if (!answer || answer->motion_id() != goal_id || answer->phase() != "ready") missing.push_back(member);
    }
    if (missing.empty()) break;
    if (last - waited_from > join_timeout) {
      publish_formation("aborted", goal_id, centre_goal.x(), centre_goal.y());
      return result(DRIVER_FAILED, text::join(missing, ", ") + " did not join " + team_->name + " within " +
                                       fmt(join_timeout) + " s", pose_values());
    }
    auto next = port_.wait_newer(last, 2000ms);
    if (!next) {
      publish_formation("aborted", goal_id, centre_goal.x(), centre_goal.y());
      return result(DRIVER_TIMEOUT, "the world simulation stopped advancing while " + label, pose_values());
    }
    last = next->sim_time();
  }

  // 2. Drive the leader's slot to where it is when the centre is at its goal.
  const Eigen::Vector2d own_goal = geometry_->slot_position(robot_, centre_goal, self->theta());
  const double distance = std::max(1e-6, (own_goal - Eigen::Vector2d{self->x(), self->y()}).norm());
  publish_formation("moving", goal_id, centre_goal.x(), centre_goal.y());
  set_progress([this, own_goal, distance, label] {
    auto now = state();
    const EntityState* me = now ? find_entity(*now, robot_) : nullptr;
    if (me == nullptr) return std::make_pair(0.0, label);
    const double remaining = (own_goal - Eigen::Vector2d{me->x(), me->y()}).norm();
    return std::make_pair(1.0 - remaining / distance, label + ": " + fmt(remaining) + " m to go");
  });
  // In short hops, each only once every follower is close to its slot: a follower
  // that falls behind (a starved process, an obstacle) makes the leader wait for it
  // instead of breaking the formation and dropping the load.
  const double tolerance = team_property(*team_, "slot_tolerance_m", 0.05);
  const double wait_beyond = std::max(2.0 * tolerance, 0.4 * team_property(*team_, "break_distance_m", 0.3));
  DriverResult out = result(DRIVER_OK, "", pose_values());
  double waiting_since = -1.0;
  while (true) {
    auto now = state();
    const EntityState* me = now ? find_entity(*now, robot_) : nullptr;
    if (me == nullptr) return result(DRIVER_FAILED, robot_ + " is not in the world state");
    const Eigen::Vector2d here{me->x(), me->y()};
    const Eigen::Vector2d to_go = own_goal - here;
    if (to_go.norm() <= 1e-3) break;
    double worst = 0.0;
    std::string laggard;
    for (const auto& [member, slot] : geometry_->slots()) {
      const EntityState* other = member == robot_ ? nullptr : find_entity(*now, member);
      if (other == nullptr) continue;
      const double error = geometry_->slot_error(member, pose_of(*other), pose_of(*me));
      if (error > worst) {
        worst = error;
        laggard = member;
      }
    }
    if (worst > wait_beyond) {
      if (waiting_since < 0.0) waiting_since = now->sim_time();
      if (now->sim_time() - waiting_since > join_timeout) {
        publish_formation("aborted", goal_id, centre_goal.x(), centre_goal.y());
        return result(DRIVER_FAILED, laggard + " fell behind its slot in " + team_->name + " (" + fmt(worst) + " m)",
                      pose_values());
      }
      if (cancel_requested()) {
        publish_formation("aborted", goal_id, centre_goal.x(), centre_goal.y());
        return cancelled_result();
      }
      if (!port_.wait_newer(now->sim_time(), 2000ms)) {
        publish_formation("aborted", goal_id, centre_goal.x(), centre_goal.y());
        return result(DRIVER_TIMEOUT, "the world simulation stopped advancing while " + label, pose_values());
      }
      continue;
    }
    waiting_since = -1.0;
    const Eigen::Vector2d hop = to_go.norm() <= kHopM ? own_goal : here + to_go.normalized() * kHopM;
    WorldCommand command;
    command.op(WORLD_MOVE_TO);
    command.x(hop.x());
    command.y(hop.y());
    command.stop_distance(0.0);
    command.speed_mps(speed);
    out = outcome_of(world(command, timeout_for(kHopM / speed)), label);
    if (out.code() != DRIVER_OK) {
      publish_formation("aborted", goal_id, centre_goal.x(), centre_goal.y());
      return out;
    }
  }
  // 3. The load must have come along: a broken formation drops it.
  if (auto now = state()) {
    const std::string load = object.empty() ? team_->carries : object;
    if (!load.empty() && !rides_on(*now, load, team_->name)) {
      publish_formation("aborted", goal_id, centre_goal.x(), centre_goal.y());
      return result(DRIVER_FAILED, load + " fell off " + team_->name + " on the way", pose_values());
    }
  }
  publish_formation("arrived", goal_id, centre_goal.x(), centre_goal.y());
  out.message(team_->name + " arrived at " + target.text() + (object.empty() ? "" : " with " + object) +
              " (centre " + point_text(centre_goal.x(), centre_goal.y()) + ")");
  out.values({point_arg("centre", centre_goal.x(), centre_goal.y())});
  return out;
}

DriverResult Driver::follow_formation(const Target& target) {
  auto world_state = state();
  if (!world_state) return result(DRIVER_FAILED, "no world state received yet");
  const EntityState* team = find_entity(*world_state, team_->name);
  if (team == nullptr) return result(DRIVER_FAILED, "the world does not show " + team_->name);
  auto goal_point = locate(target);
  if (!goal_point) return result(DRIVER_REJECTED, goal_point.error().message);
  const std::string& leader = team_->leader;
  const double approach = team_property(*team_, "approach_distance_m", 0.5);
  const double tolerance = team_property(*team_, "slot_tolerance_m", 0.05);
  const double join_timeout = team_property(*team_, "join_timeout_s", 30.0);
  const double speed = team_property(*team_, "speed_mps", 0.4);
  const Eigen::Vector2d expected_goal = formation::centre_goal(
      {team->x(), team->y()}, {goal_point->first, goal_point->second}, target.is_point, approach);
  const double travel = (expected_goal - Eigen::Vector2d{team->x(), team->y()}).norm() / speed;
  const std::string label = "holding my slot in " + team_->name + " (leader " + leader + ")";
  set_progress([label] { return std::make_pair(0.0, label + ": waiting for the leader"); });

  std::string motion;  // the leader's motion this follower has joined
  bool ready_sent = false;
  formation::VelocityEstimate leader_velocity;
  const double started = world_state->sim_time();
  double last = started;
  while (true) {
    if (cancel_requested()) {
      publish_formation("aborted", motion, expected_goal.x(), expected_goal.y());
      return cancelled_result();
    }
    auto now = state();
    const EntityState* lead = now ? find_entity(*now, leader) : nullptr;
    const EntityState* self = now ? find_entity(*now, robot_) : nullptr;
    if (lead == nullptr || self == nullptr) return result(DRIVER_FAILED, "lost sight of the leader " + leader, pose_values());
    auto announced = formation_->latest(team_->name, leader);
    if (motion.empty() && announced && announced->phase() == "announce" &&
        (Eigen::Vector2d{announced->centre_x(), announced->centre_y()} - expected_goal).norm() < kSameGoalM) {
      motion = announced->motion_id();
      spdlog::info("{}: joins {}'s motion {} of {}", robot_, leader, motion, team_->name);
    }
    if (motion.empty() && now->sim_time() - started > join_timeout) {
      return result(DRIVER_FAILED, leader + " announced no motion of " + team_->name + " to " + target.text() + " within " +
                                       fmt(join_timeout) + " s", pose_values());
    }
    if (!motion.empty() && now->sim_time() - started > join_timeout + 3.0 * travel + 10.0) {
      publish_formation("aborted", motion, expected_goal.x(), expected_goal.y());
      return result(DRIVER_TIMEOUT, team_->name + "'s motion did not end in time", pose_values());
    }
    leader_velocity.add(now->sim_time(), {lead->x(), lead->y()});
    const Eigen::Vector2d centre = geometry_->centre_from(leader, pose_of(*lead));
    const Eigen::Vector2d slot = geometry_->slot_position(robot_, centre, lead->theta());
    const formation::FollowerCommand command =
        formation::follow_slot({self->x(), self->y()}, slot, leader_velocity.velocity(), kLeadTimeS);
    const bool same_motion = announced && !motion.empty() && announced->motion_id() == motion;
    if (same_motion && announced->phase() == "aborted") {
      return result(DRIVER_FAILED, leader + " stopped " + team_->name + "'s motion", pose_values());
    }
    if (command.error <= tolerance) {
      if (same_motion && announced->phase() == "announce" && !ready_sent) {
        publish_formation("ready", motion, expected_goal.x(), expected_goal.y());
        ready_sent = true;
      }
      if (same_motion && announced->phase() == "arrived") {
        publish_formation("arrived", motion, expected_goal.x(), expected_goal.y());
        return result(DRIVER_OK, "held my slot in " + team_->name + " to " + target.text(), pose_values());
      }
    } else {
      WorldCommand move;
      move.op(WORLD_MOVE_TO);
      move.x(command.waypoint.x());
      move.y(command.waypoint.y());
      move.stop_distance(0.0);
      auto reply = world(move, timeout_for(command.error / caps_.speed_mps + 1.0));
      if (cancel_requested()) continue;
      if (!reply) return result(DRIVER_TIMEOUT, "the world simulation did not answer while " + label, pose_values());
      if (!reply->ok() && reply->error() != "superseded") return result(DRIVER_FAILED, reply->error(), pose_values());
    }
    auto next = port_.wait_newer(last, 2000ms);
    if (!next) return result(DRIVER_TIMEOUT, "the world simulation stopped advancing while " + label, pose_values());
    last = next->sim_time();
  }
}

std::optional<Observation> Driver::observe_object(const std::string& object, const std::string& near_container,
                                                  cv::Mat* frame_out) {
  auto world_state = state();
  if (!world_state) return std::nullopt;
  // A fresh frame: the object has just come to rest.
  if (auto next = port_.wait_newer(world_state->sim_time(), 2000ms)) world_state = next;
  if (camera_) {
    auto frame = camera_->observe(*world_state);
    if (!frame) return std::nullopt;
    if (frame_out != nullptr) *frame_out = frame->image;
    for (const perception::Sighting& sighting : frame->sightings) {
      if (sighting.observation.object() == object) return sighting.observation;
    }
    return std::nullopt;
  }
  const EntityState* item = find_entity(*world_state, object);  // no camera: the robot's own sense of it
  if (item == nullptr) return std::nullopt;
  Observation seen;
  seen.object(object);
  seen.support(item->support());
  seen.relation(item->support() == near_container ? "inside" : item->support() == "floor" ? "outside" : "on");
  seen.has_position(true);
  seen.x(item->x());
  seen.y(item->y());
  seen.confidence(1.0);
  return seen;
}

DriverResult Driver::push_into(const std::string& object, const std::string& into) {
  if (!caps_.has_arm) return result(DRIVER_FAILED, robot_ + " has no arm");
  auto world_state = state();
  if (!world_state) return result(DRIVER_FAILED, "no world state received yet");
  // The box that rides on `into` (a team or a robot).
  const EntityState* box = nullptr;
  for (const EntityState& entity : world_state->entities()) {
    const scenario::ObjectSpec* spec = scenario_.object(entity.name());
    if (entity.kind() == "object" && entity.support() == into && spec != nullptr && spec->container_size_m) box = &entity;
  }
  if (box == nullptr) return result(DRIVER_REJECTED, into + " carries no box to push " + object + " into");
  const std::string box_name = box->name();
  Target aim;
  aim.is_point = true;
  aim.x = box->x();
  aim.y = box->y();
  DriverResult pushed = push(object, aim);
  if (pushed.code() != DRIVER_OK) return pushed;
  cv::Mat frame;
  const auto seen = observe_object(object, box_name, &frame);
  std::string how = camera_ ? "the camera" : "the arm's sensors";
  bool inside = seen && seen->support() == box_name;
  // The detector judges by colour blobs and planes; where it is asked to, a
  // vision-language model looks at the same frame and has the last word.
  if (vision_ != nullptr && camera_ && camera_->config().vlm_check && !frame.empty()) {
    const scenario::ObjectSpec* spec = scenario_.object(object);
    const std::string look = spec != nullptr && !spec->color.empty() ? "the " + spec->color + " object (" + object + ")" : object;
    const std::string question = "This is the view of " + robot_ + "'s camera, looking down. Is " + look +
                                 " inside the open box " + box_name + " (the grey rectangle) now?";
    auto verdict = vision_->ask(question, frame);
    if (!verdict) {
      spdlog::warn("{}: VLM check unavailable ({}); the detector decides", robot_, verdict.error().message);
      how += "; the VLM check was unavailable: " + verdict.error().message;
    } else if (verdict->answer == VisionVerdict::Answer::kUnsure) {
      how += "; the VLM (" + verdict->model + ") was unsure: " + verdict->reason;
    } else {
      inside = verdict->answer == VisionVerdict::Answer::kYes;
      how = "the VLM (" + verdict->model + ") on the camera's frame: " + verdict->reason;
    }
  }
  if (inside) {
    return result(DRIVER_OK, "pushed " + object + " into " + box_name + " on " + into + " (" + how + ": inside)",
                  seen ? std::vector<Arg>{point_arg("position", seen->x(), seen->y())} : std::vector<Arg>{});
  }
  const std::string where = seen && seen->support() != box_name ? perception::describe(*seen, box_name)
                            : seen                             ? object + " is not inside it"
                                                               : object + " is out of sight";
  RawEvent event;
  event.id(robot_ + "-" + object + "-not-in-" + box_name + "-" + std::to_string(static_cast<long long>(wall_now_s() * 1000)));
  event.source(robot_);
  event.text(object + " has not fallen into " + box_name + ": " + where);
  event.stamp(wall_now_s());
  if (seen && seen->support() != box_name) event.observations().push_back(*seen);  // where it is, if the camera knows
  if (events_) events_(event);
  return result(DRIVER_FAILED, object + " did not land in " + box_name + " (" + how + ": " + where + ")",
                seen ? std::vector<Arg>{point_arg("position", seen->x(), seen->y())} : std::vector<Arg>{});
}

}  // namespace comuros::driver_sim
