// The simulated driver of one robot: runs DriverGoals (one at a time) as
// sequences of world operations through a WorldPort, answers each goal id
// exactly once, cancels on request and can resume a cancelled primitive.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "comuros/dds/types.h"
#include "comuros/driver_sim/formation_port.h"
#include "comuros/driver_sim/port.h"
#include "comuros/driver_sim/vision_check.h"
#include "comuros/formation/formation.h"
#include "comuros/perception/observer.h"
#include "comuros/scenario/scenario.h"

namespace comuros::driver_sim {

struct Capabilities {
  bool has_posture = false;   // quadrupeds (standing | sitting) and drones (landed | flying)
  bool has_arm = false;
  bool has_carrier = false;
  bool can_fly = false;
  bool fixed_base = false;
  double speed_mps = 0.5;
  double arm_reach_m = 0.0;
  double reach_time_s = 1.0;
  double push_speed_mps = 0.2;
  double take_off_time_s = 2.0;
  double land_time_s = 2.0;
  double approach_distance_m = 0.3;
  double camera_range_m = 0.0;
  double sit_time_s = 1.5;
  double stand_time_s = 1.5;
  double pick_time_s = 2.0;
  double place_time_s = 2.0;
  double search_lane_spacing_m = 1.5;   // drones: distance between the lanes of a search pattern
  std::vector<std::string> primitives;  // what this robot type offers

  static Capabilities from_spec(const scenario::RobotSpec& spec);
};

// A primitive's argument after parsing: a point, an entity name or a number.
struct Target {
  bool is_point = false;
  double x = 0.0;
  double y = 0.0;
  std::string name;
  double number = 0.0;  // number arguments (seconds, offsets)
  std::string text() const;
};

// "(4, 0)", "4,0", "4 0" -> point.
std::optional<Target> parse_point_text(const std::string& text);

class Driver {
 public:
  using Reply = std::function<void(DriverResult)>;
  using FeedbackSink = std::function<void(const DriverFeedback&)>;

  Driver(const scenario::Scenario& scenario, const std::string& robot, WorldPort& port, FeedbackSink feedback);
  ~Driver();  // shutdown("driver stopping") unless done already
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  const std::string& robot() const { return robot_; }
  const Capabilities& capabilities() const { return caps_; }

  // Never blocks: the reply comes when the goal ends (or at once when it is rejected
  // or a repeat). Goals for other robots must be filtered by the caller.
  void submit(const DriverGoal& goal, Reply reply);
  // goal_id "" = whatever is running. Halts the robot in any case; blocks briefly
  // (up to about 2 s) until the running goal has ended.
  void cancel(const std::string& goal_id, const std::string& reason);
  // Cancels the running goal and stops the threads. False if the running goal
  // did not end within `timeout` (the world does not answer): the threads are
  // then still running and the process should exit without destructors.
  bool shutdown(const std::string& reason, std::chrono::milliseconds timeout = std::chrono::seconds(5));
  std::string running_goal() const;

  // Optional parts, attached before goals arrive. The formation channel lets the
  // members of the robot's team agree on their motions; the camera checks where
  // a pushed object landed; the event sink reports what the camera saw go wrong.
  using EventSink = std::function<void(const RawEvent&)>;
  void attach_formation(FormationPort& port);
  void attach_camera(perception::Observer observer);
  void set_event_sink(EventSink sink);
  // A vision-language model the camera checks may also ask (perception vlm_check).
  void attach_vision(VisionPort& port);

 private:
  struct Job {
    DriverGoal goal;
    std::vector<Reply> replies;
  };
  struct Saved {
    std::string goal_id;
    std::string primitive;
    std::vector<Arg> args;
  };
  // True when a resume goal asks for the saved primitive: same name (or none) and same args (or none).
  static bool resumes_saved(const Saved& saved, const DriverGoal& goal);

  void worker();
  void feedback_loop();
  DriverResult execute(const DriverGoal& goal);
  DriverResult run_primitive(const std::string& primitive, const std::vector<Arg>& args, const std::string& goal_id);

  // Primitive bodies: each returns the result (code, message, values).
  DriverResult move(const Target& target, const std::string& verb);
  DriverResult posture(const std::string& posture);
  DriverResult carry(const std::string& object, const Target& target);
  DriverResult drop_off(const std::string& object, const Target& target);
  DriverResult search(const std::string& area);
  DriverResult find(const std::string& object);
  DriverResult pick(const std::string& object);
  DriverResult take(const std::string& object, const std::string& from);
  DriverResult place(const std::string& object, const std::string& target);
  DriverResult fly_to(const Target& target);
  DriverResult hover(double seconds);
  DriverResult describe();
  DriverResult reach(const Target& target);
  DriverResult push(const std::string& object, const Target& target);
  DriverResult take_slot(const std::string& leader, double dx, double dy);
  DriverResult follow(const std::string& leader, double dx, double dy, double seconds);
  // formation_motion.cpp: the team's move (the leader drives, followers hold their slots),
  // with `object` ("" for none) in the team's box; and an arm's push into a carried box.
  DriverResult formation_move(const Target& target, const std::string& object, const std::string& goal_id);
  DriverResult lead_formation(const Target& target, const std::string& object, const std::string& goal_id);
  DriverResult follow_formation(const Target& target);
  DriverResult push_into(const std::string& object, const std::string& into);
  // Where `object` is as the camera sees it now (ground truth without a camera): support and position.
  // `frame`: the camera's image it was judged from (empty without a camera).
  std::optional<Observation> observe_object(const std::string& object, const std::string& near_container,
                                            cv::Mat* frame = nullptr);
  void publish_formation(const std::string& phase, const std::string& motion_id, double cx, double cy);

  // Where a target is now: its point, or the named entity's position (error text if unknown).
  Expected<std::pair<double, double>> locate(const Target& target) const;
  // The point at offset (dx ahead, dy left) in the leader's frame, from the latest world state.
  Expected<std::pair<double, double>> slot_of(const std::string& leader, double dx, double dy) const;
  // Waits `seconds` of simulated time (ends early on a cancel): false if cancelled or the world stalls.
  bool wait_sim(double seconds);

  // One world operation; checks for a cancel before sending.
  Expected<WorldReply> world(WorldCommand command, std::chrono::milliseconds timeout);
  void send_halt();
  bool cancel_requested() const;
  DriverResult cancelled_result() const;
  DriverResult outcome_of(const Expected<WorldReply>& reply, const std::string& doing);
  std::optional<WorldState> state() const { return port_.latest(); }
  std::string resolve_name(const std::string& name) const;
  std::chrono::milliseconds timeout_for(double sim_seconds) const;
  void set_progress(std::function<std::pair<double, std::string>()> fn);
  // Progress of an action that takes `duration` simulated seconds from `start`;
  // `instant_fraction` is reported for an action of no duration.
  void set_timed_progress(double start, double duration, const std::string& label, double instant_fraction);
  DriverResult result(DriverResultCode code, std::string message, std::vector<Arg> values = {}) const;
  std::vector<Arg> pose_values() const;

  scenario::Scenario scenario_;
  std::string robot_;
  Capabilities caps_;
  const scenario::TeamSpec* team_ = nullptr;      // into scenario_, or nullptr
  std::optional<formation::Geometry> geometry_;
  FormationPort* formation_ = nullptr;
  std::optional<perception::Observer> camera_;
  VisionPort* vision_ = nullptr;
  EventSink events_;
  WorldPort& port_;
  FeedbackSink feedback_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;      // worker: a job arrived or stopping
  std::condition_variable ended_;     // a job ended
  std::condition_variable stop_cv_;   // feedback loop: stopping
  std::optional<Job> current_;        // running (or about to run)
  bool job_pending_ = false;          // current_ set, worker has not picked it yet
  bool cancel_ = false;
  std::string cancel_reason_;
  bool stopping_ = false;
  std::map<std::string, DriverResult> results_;  // goal id -> result (idempotency)
  std::deque<std::string> result_order_;
  std::optional<Saved> saved_;
  std::function<std::pair<double, std::string>()> progress_;
  std::mutex halt_mutex_;

  std::thread worker_;
  std::thread feedback_thread_;
};

}  // namespace comuros::driver_sim
