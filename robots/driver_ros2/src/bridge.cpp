#include "comuros/driver_ros2/bridge.h"

#include <cmath>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include <spdlog/spdlog.h>

#include "comuros/clock.h"
#include "comuros/dds/args.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/request_reply.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/driver_ros2/ros_types.h"
#include "comuros/text.h"

namespace comuros::driver_ros2 {

namespace {

constexpr std::size_t kRememberedResults = 1000;
constexpr const char* kSignatures = "go_to(target: point {x, y} or text \"(x, y)\"), stop()";

std::string fmt(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

// "(4, 0)", "4,0", "4 0".
std::optional<std::pair<double, double>> parse_point(const std::string& raw) {
  std::string t = text::trim(raw);
  if (!t.empty() && (t.front() == '(' || t.front() == '[')) t = t.substr(1);
  if (!t.empty() && (t.back() == ')' || t.back() == ']')) t.pop_back();
  for (char& c : t) c = c == ',' ? ' ' : c;
  char* end = nullptr;
  const double x = std::strtod(t.c_str(), &end);
  if (end == t.c_str()) return std::nullopt;
  const char* second = end;
  const double y = std::strtod(second, &end);
  if (end == second || !text::trim(end).empty() || !std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
  return std::make_pair(x, y);
}

using dds::number_arg;
using dds::point_arg;

}  // namespace

struct Ros2Bridge::Impl {
  using GoalReplier = dds::Replier<DriverGoal, DriverResult>;
  using Reply = GoalReplier::Reply;

  struct Job {
    DriverGoal goal;
    std::vector<Reply> replies;
    double target_x = 0.0;
    double target_y = 0.0;
    double start_distance = 0.0;
    std::chrono::steady_clock::time_point next_feedback;
  };
  struct Pose {
    double x = 0.0, y = 0.0, yaw = 0.0;
    std::chrono::steady_clock::time_point received;
  };

  Impl(dds::Participant& comuros, dds::Participant& ros, BridgeConfig cfg)
      : config(std::move(cfg)),
        cmd_vel_name(dds_topic_name(config.ros_namespace, "cmd_vel")),
        odom_name(dds_topic_name(config.ros_namespace, "odom")),
        link(topics::driver_topics(config.robot)),
        cmd_vel(ros, dds::TopicDef<Twist>{cmd_vel_name, dds::QosOptions::command(10)}),
        feedback_writer(comuros, link.feedback),
        state_writer(comuros, link.state) {
    // Best effort matches both reliable and best-effort odometry publishers.
    odom_reader = std::make_unique<dds::Reader<Odometry>>(
        ros, dds::TopicDef<Odometry>{odom_name, dds::QosOptions::stream()},
        [this](const Odometry& odom) { on_odometry(odom); });
    cancel_reader = std::make_unique<dds::Reader<DriverCancel>>(comuros, link.cancel,
                                                                [this](const DriverCancel& c) { on_cancel(c); });
    goal_replier = std::make_unique<GoalReplier>(comuros, link.goal, link.result,
                                                 [this](const DriverGoal& goal, Reply reply) {
                                                   if (goal.robot() != config.robot) {  // misaddressed: refused
                                                     reply(result(goal, DRIVER_REJECTED,
                                                                  "a goal for robot '" + goal.robot() + "' on " +
                                                                      link.goal.name + ": not run",
                                                                  false));
                                                     return;
                                                   }
                                                   submit(goal, std::move(reply));
                                                 });
    control_thread = std::thread([this] { control_loop(); });
    state_thread = std::thread([this] { state_loop(); });
  }

  ~Impl() { shutdown(); }

  void shutdown() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (stopping) return;
      stopping = true;
      if (job) cancel_reason = "driver stopping";
    }
    wake.notify_all();
    if (control_thread.joinable()) control_thread.join();
    if (state_thread.joinable()) state_thread.join();
    goal_replier.reset();
    cancel_reader.reset();
    odom_reader.reset();
    publish_twist(0.0, 0.0);
  }

  void on_odometry(const Odometry& odom) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      Pose p;
      p.x = odom.pose_().pose_().position_().x_();
      p.y = odom.pose_().pose_().position_().y_();
      p.yaw = yaw_of(odom.pose_().pose_().orientation_());
      p.received = std::chrono::steady_clock::now();
      pose = p;
      travelled_m += last_pose ? std::hypot(p.x - last_pose->x, p.y - last_pose->y) : 0.0;
      last_pose = p;
    }
    wake.notify_all();
  }

  DriverResult result(const DriverGoal& goal, DriverResultCode code, std::string message, bool with_pose) const {
    DriverResult out;
    out.robot(config.robot);
    out.goal_id(goal.goal_id());
    out.code(code);
    out.message(std::move(message));
    if (with_pose && pose) {
      out.values({point_arg("pose", pose->x, pose->y), number_arg("theta", pose->yaw)});
    }
    return out;
  }

  void remember(const std::string& goal_id, const DriverResult& outcome) {
    results[goal_id] = outcome;
    result_order.push_back(goal_id);
    while (result_order.size() > kRememberedResults) {
      results.erase(result_order.front());
      result_order.pop_front();
    }
  }

  void submit(const DriverGoal& goal, Reply reply) {
    std::unique_lock<std::mutex> lock(mutex);
    const std::string& id = goal.goal_id();
    const auto answer = [&](const DriverResult& outcome) {
      lock.unlock();
      reply(outcome);
    };
    if (stopping) return answer(result(goal, DRIVER_REJECTED, config.robot + "'s driver is stopping", false));
    if (id.empty()) return answer(result(goal, DRIVER_REJECTED, "goal_id is empty: every goal needs a unique id", false));
    if (job && job->goal.goal_id() == id) {
      job->replies.push_back(std::move(reply));  // a repeat of the running goal
      return;
    }
    if (auto known = results.find(id); known != results.end()) {
      if (!(goal.resume() && known->second.code() == DRIVER_CANCELLED)) return answer(known->second);
    }
    if (job) return answer(result(goal, DRIVER_REJECTED, "busy with goal " + job->goal.goal_id(), false));
    std::string primitive = goal.primitive();
    std::vector<Arg> args = goal.args();
    if (goal.resume() && saved && (primitive.empty() || primitive == "go_to") &&
        (args.empty() || (args.size() == 1 && args[0].kind() == ARG_POINT && args[0].x() == saved->first &&
                          args[0].y() == saved->second))) {
      primitive = "go_to";
      args = {point_arg("target", saved->first, saved->second)};
      saved.reset();
    }
    if (primitive == "stop") {
      lock.unlock();
      publish_twist(0.0, 0.0);
      lock.lock();
      DriverResult outcome = result(goal, DRIVER_OK, "stopped", true);
      remember(id, outcome);
      return answer(outcome);
    }
    if (primitive != "go_to") {
      return answer(result(goal, DRIVER_REJECTED,
                           "unknown primitive '" + primitive + "' for " + config.robot + "; expected one of: " +
                               kSignatures,
                           false));
    }
    std::optional<std::pair<double, double>> target;
    if (args.size() == 1 && args[0].kind() == ARG_POINT && std::isfinite(args[0].x()) && std::isfinite(args[0].y())) {
      target = std::make_pair(args[0].x(), args[0].y());
    } else if (args.size() == 1 && args[0].kind() == ARG_STRING) {
      target = parse_point(args[0].text());
    }
    if (!target) {
      return answer(result(goal, DRIVER_REJECTED,
                           "wrong arguments for go_to; expected go_to(target: point {x, y}) in the odom frame "
                           "(this bridge knows no names)",
                           false));
    }
    if (!pose) {
      return answer(result(goal, DRIVER_FAILED, "no odometry received yet on " + odom_name, false));
    }
    Job next;
    next.goal = goal;
    next.replies.push_back(std::move(reply));
    next.target_x = target->first;
    next.target_y = target->second;
    next.start_distance = std::max(1e-6, std::hypot(target->first - pose->x, target->second - pose->y));
    next.next_feedback = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
    job = std::move(next);
    cancel_reason.clear();
    lock.unlock();
    spdlog::info("{}: goal {} go_to ({}, {})", config.robot, id, fmt(target->first), fmt(target->second));
    wake.notify_all();
  }

  void on_cancel(const DriverCancel& cancel) {
    if (cancel.robot() != config.robot) return;
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!job || (!cancel.goal_id().empty() && cancel.goal_id() != job->goal.goal_id())) return;
      cancel_reason = cancel.reason().empty() ? "requested" : cancel.reason();
    }
    publish_twist(0.0, 0.0);  // at once, not at the next control tick
    wake.notify_all();
  }

  void publish_twist(double linear, double angular) {
    if (Status s = cmd_vel.write(make_twist(linear, angular)); !s) spdlog::warn("{}", s.error().message);
  }

  void publish_feedback(const std::string& goal_id, double progress, const std::string& detail) {
    DriverFeedback feedback;
    feedback.robot(config.robot);
    feedback.goal_id(goal_id);
    feedback.progress(std::clamp(progress, 0.0, 1.0));
    feedback.detail(detail);
    feedback.stamp(wall_now_s());
    if (Status s = feedback_writer.write(feedback); !s) spdlog::warn("{}", s.error().message);
  }

  // Ends the running job (mutex held by the caller through `lock`).
  void end_job(std::unique_lock<std::mutex>& lock, DriverResultCode code, const std::string& message) {
    DriverResult outcome = result(job->goal, code, message, true);
    if (code == DRIVER_CANCELLED) saved = std::make_pair(job->target_x, job->target_y);
    remember(job->goal.goal_id(), outcome);
    std::vector<Reply> replies = std::move(job->replies);
    const std::string goal_id = job->goal.goal_id();
    job.reset();
    cancel_reason.clear();
    lock.unlock();
    publish_twist(0.0, 0.0);
    publish_feedback(goal_id, code == DRIVER_OK ? 1.0 : 0.0, message);
    spdlog::info("{}: goal {} -> {} {}", config.robot, goal_id, static_cast<int>(code), message);
    for (Reply& reply : replies) reply(outcome);
    lock.lock();
  }

  void control_loop() {
    std::unique_lock<std::mutex> lock(mutex);
    while (!stopping || job) {
      wake.wait_for(lock, config.control_period);
      if (!job) continue;
      const auto now = std::chrono::steady_clock::now();
      if (stopping && cancel_reason.empty()) cancel_reason = "driver stopping";
      if (!cancel_reason.empty()) {
        end_job(lock, DRIVER_CANCELLED, "cancelled: " + cancel_reason);
        continue;
      }
      const double deadline = job->goal.header().deadline_unix_s();
      if (deadline > 0.0 && wall_now_s() > deadline) {
        end_job(lock, DRIVER_TIMEOUT, "the goal's deadline passed before " + config.robot + " arrived");
        continue;
      }
      if (!pose || now - pose->received > config.odom_timeout) {
        end_job(lock, DRIVER_FAILED,
                "no odometry on " + odom_name + " for " + std::to_string(config.odom_timeout.count()) +
                    " ms; stopped the robot");
        continue;
      }
      const VelocityCommand command =
          go_to_command(pose->x, pose->y, pose->yaw, job->target_x, job->target_y, config.limits);
      if (command.arrived) {
        end_job(lock, DRIVER_OK, "arrived at (" + fmt(job->target_x) + ", " + fmt(job->target_y) + ")");
        continue;
      }
      const bool feedback_due = now >= job->next_feedback;
      if (feedback_due) job->next_feedback = now + std::chrono::milliseconds(500);
      const std::string goal_id = job->goal.goal_id();
      const double progress = 1.0 - command.remaining_m / job->start_distance;
      const std::string detail = "going to (" + fmt(job->target_x) + ", " + fmt(job->target_y) + "): " +
                                 fmt(command.remaining_m) + " m to go";
      lock.unlock();
      publish_twist(command.linear_mps, command.angular_rps);
      if (feedback_due) publish_feedback(goal_id, progress, detail);
      lock.lock();
    }
  }

  void state_loop() {
    std::unique_lock<std::mutex> lock(mutex);
    while (!stopping) {
      if (pose) {
        DriverState state;
        state.robot(config.robot);
        Pose2D p;
        p.x(pose->x);
        p.y(pose->y);
        p.theta(pose->yaw);
        state.pose(p);
        KeyValue motion;
        motion.key("motion");
        motion.value(job ? "moving" : "stopped");
        state.descriptors({motion});
        state.battery(std::clamp(1.0 - 0.002 * travelled_m, 0.0, 1.0));  // no battery topic: estimated from distance
        state.stamp(wall_now_s());
        lock.unlock();
        if (Status s = state_writer.write(state); !s) spdlog::warn("{}", s.error().message);
        lock.lock();
      }
      wake.wait_for(lock, std::chrono::milliseconds(100), [&] { return stopping; });
    }
  }

  BridgeConfig config;
  std::string cmd_vel_name;
  std::string odom_name;
  topics::DriverTopics link;  // comuros/driver/<robot>/...
  dds::Writer<Twist> cmd_vel;
  dds::Writer<DriverFeedback> feedback_writer;
  dds::Writer<DriverState> state_writer;

  mutable std::mutex mutex;
  mutable std::condition_variable wake;
  std::optional<Pose> pose;
  std::optional<Pose> last_pose;
  double travelled_m = 0.0;
  std::optional<Job> job;
  std::string cancel_reason;
  std::optional<std::pair<double, double>> saved;  // target of the cancelled go_to
  std::map<std::string, DriverResult> results;
  std::deque<std::string> result_order;
  bool stopping = false;

  std::thread control_thread;
  std::thread state_thread;
  std::unique_ptr<dds::Reader<Odometry>> odom_reader;
  std::unique_ptr<dds::Reader<DriverCancel>> cancel_reader;
  std::unique_ptr<GoalReplier> goal_replier;
};

Ros2Bridge::Ros2Bridge(dds::Participant& comuros, dds::Participant& ros, BridgeConfig config)
    : impl_(std::make_unique<Impl>(comuros, ros, std::move(config))) {}

Ros2Bridge::~Ros2Bridge() = default;

bool Ros2Bridge::wait_for_odometry(std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->wake.wait_for(lock, timeout, [&] { return impl_->pose.has_value(); });
}

void Ros2Bridge::shutdown() { impl_->shutdown(); }

}  // namespace comuros::driver_ros2
