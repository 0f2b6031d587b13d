#include "comuros/driver_sim/node.h"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>

#include <spdlog/spdlog.h>

#include "comuros/dds/reader.h"
#include "comuros/dds/request_reply.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/driver_sim/camera_watcher.h"
#include "comuros/driver_sim/driver.h"
#include "comuros/driver_sim/perception.h"
#include "comuros/driver_sim/port.h"

namespace comuros::driver_sim {

namespace {

using namespace std::chrono_literals;

class DdsWorldPort : public WorldPort {
 public:
  DdsWorldPort(dds::Participant& participant, const std::string& robot)
      : requester_(participant, topics::kWorldCommand, topics::kWorldReply, "driver/" + robot) {}
  Expected<WorldReply> call(const WorldCommand& command, std::chrono::milliseconds timeout) override {
    return requester_.call(command, timeout);
  }

 private:
  dds::Requester<WorldCommand, WorldReply> requester_;
};

const scenario::RobotSpec& robot_spec(const scenario::Scenario& scenario, const std::string& robot) {
  const scenario::RobotSpec* spec = scenario.robot(robot);
  if (spec == nullptr) {
    std::string known;
    for (const auto& r : scenario.robots) known += (known.empty() ? "" : ", ") + r.name;
    throw ConfigError("robot '" + robot + "' is not in scenario " + scenario.name + " (robots: " + known + ")");
  }
  return *spec;
}

class DdsFormationPort : public FormationPort {
 public:
  explicit DdsFormationPort(dds::Participant& participant)
      : writer_(participant, topics::kFormationState),
        reader_(participant, topics::kFormationState, [this](const FormationState& state) { update(state); }) {}
  void publish(const FormationState& state) override {
    if (Status s = writer_.write(state); !s) spdlog::warn("{}", s.error().message);
  }

 private:
  dds::Writer<FormationState> writer_;
  dds::Reader<FormationState> reader_;
};

// The vision route of the LLM gateway (comuros/llm/request -> reply).
class DdsVisionPort : public VisionPort {
 public:
  DdsVisionPort(dds::Participant& participant, const std::string& robot)
      : requester_(participant, topics::kLlmRequest, topics::kLlmReply, "driver-vision/" + robot) {}
  Expected<VisionVerdict> ask(const std::string& question, const cv::Mat& frame) override {
    auto request = make_vision_request(question, frame);
    if (!request) return request.error();
    auto reply = requester_.call(*request, 90s);
    if (!reply) return make_error(reply.error().code, "the LLM gateway did not answer: " + reply.error().message);
    return read_vision_reply(*reply);
  }

 private:
  dds::Requester<LlmRequest, LlmReply> requester_;
};

}  // namespace

struct DriverNode::Impl {
  using GoalReplier = dds::Replier<DriverGoal, DriverResult>;

  Impl(dds::Participant& participant, const scenario::Scenario& scenario, const std::string& robot_name,
       NodeOptions options)
      : robot(robot_spec(scenario, robot_name).name),
        team(scenario.team_of(robot) != nullptr ? scenario.team_of(robot)->name : ""),
        link(topics::driver_topics(robot)),
        port(participant, robot),
        feedback_writer(participant, link.feedback),
        state_writer(participant, link.state),
        event_writer(participant, topics::kRawEvent),
        driver(std::make_unique<Driver>(scenario, robot, port,
                                        [this](const DriverFeedback& feedback) {
                                          if (Status s = feedback_writer.write(feedback); !s) {
                                            spdlog::warn("{}", s.error().message);
                                          }
                                        })) {
    const scenario::RobotSpec& spec = robot_spec(scenario, robot);
    const bool camera = options.perception && options.perception->config.mode == perception::Mode::kCamera;
    if (!team.empty()) {
      formation_port = std::make_unique<DdsFormationPort>(participant);
      driver->attach_formation(*formation_port);
    }
    if (camera) driver->attach_camera(perception::Observer(options.perception->scene, options.perception->config, robot));
    if (camera && options.perception->config.vlm_check) {
      vision_port = std::make_unique<DdsVisionPort>(participant, robot);
      driver->attach_vision(*vision_port);
      spdlog::info("{}: camera checks also ask the gateway's vision route", robot);
    }
    driver->set_event_sink([this](const RawEvent& event) {
      spdlog::info("{}: event {}", robot, event.text());
      if (Status s = event_writer.write(event); !s) spdlog::warn("{}", s.error().message);
    });
    if (spec.watch && camera) {
      std::optional<perception::FrameWriter> frames;
      if (!options.frames_dir.empty()) {
        auto opened = perception::FrameWriter::open(options.frames_dir, robot);
        if (!opened) throw ConfigError(opened.error().message);
        frames.emplace(std::move(*opened));
      }
      camera_watcher.emplace(robot, perception::Observer(options.perception->scene, options.perception->config, robot),
                             std::move(frames));
      std::set<std::string> unknown;
      for (const scenario::ObjectSpec& object : scenario.objects)
        if (!object.known) unknown.insert(object.name);
      camera_watcher->look_out_for(std::move(unknown));
      spdlog::info("{}: camera perception ({} view, {:.1f} m)", robot,
                   perception::to_string(options.perception->config.camera.view),
                   options.perception->config.camera.range_m);
    } else if (spec.watch) {
      watcher.emplace(robot, driver->capabilities().camera_range_m);
    }
    if (!options.frames_dir.empty() && !camera_watcher) {
      spdlog::warn("{}: --frames-dir ignored: the robot does not watch with camera perception", robot);
    }
    world_reader = std::make_unique<dds::Reader<WorldState>>(participant, topics::kWorldState,
                                                             [this](const WorldState& state) { on_world(state); });
    cancel_reader = std::make_unique<dds::Reader<DriverCancel>>(
        participant, link.cancel, [this](const DriverCancel& cancel) {
          if (cancel.robot() != robot) return;  // a misaddressed cancel: not ours
          spdlog::info("{}: cancel {} ({})", robot, cancel.goal_id().empty() ? "*" : cancel.goal_id(), cancel.reason());
          driver->cancel(cancel.goal_id(), cancel.reason());
        });
    // The robot's agent writes its robot state to this driver too
    // (comuros/driver/<robot>/agent). When it is gone (killed, machine lost)
    // nobody waits for this driver's result any more and the task manager
    // replans the robot's work: stop the running goal instead of finishing it
    // behind everyone's back. The returning agent reads the real state from
    // the driver's state topic. Gone: the instance ended, or silent for
    // kAgentSilence (the deadline requested: agents write the state at least
    // every 2 s; a killed process's instances do not reliably end on this
    // DDS stack).
    agent_reader = std::make_unique<dds::Reader<RobotState>>(
        participant, link.agent, [](const RobotState&) {},
        [this](const RobotState& key, dds::InstanceGone) {
          if (key.robot() == robot) agent_gone("its robot_state instance ended");
        },
        dds::Reader<RobotState>::Deadline{kAgentSilence, [this](const RobotState& key) {
                                            if (key.robot() != robot) return;
                                            agent_gone("no robot_state from it for " +
                                                       std::to_string(kAgentSilence.count()) + " ms");
                                          }});
    goal_replier = std::make_unique<GoalReplier>(participant, link.goal, link.result,
                                                 [this](const DriverGoal& goal, GoalReplier::Reply reply) {
                                                   if (goal.robot() != robot) {  // misaddressed: refused, not run
                                                     DriverResult refused;
                                                     refused.robot(robot);
                                                     refused.goal_id(goal.goal_id());
                                                     refused.code(DRIVER_REJECTED);
                                                     refused.message("a goal for robot '" + goal.robot() +
                                                                     "' on " + link.goal.name + ": not run");
                                                     reply(std::move(refused));
                                                     return;
                                                   }
                                                   // The state the goal left behind goes out before its
                                                   // result, not up to 100 ms later: the agent reports the
                                                   // step finished with the state that shows it.
                                                   driver->submit(goal, [this, reply = std::move(reply)](DriverResult result) {
                                                     write_state_if_changed(/*at_once=*/true);
                                                     reply(std::move(result));
                                                   });
                                                 });
    state_thread = std::thread([this] { publish_states(); });
  }

  ~Impl() {
    shutdown(5s);
    stop_states();
    goal_replier.reset();
    agent_reader.reset();
    cancel_reader.reset();
    world_reader.reset();
  }

  void on_world(const WorldState& state) {
    port.update(state);
    if (const EntityState* self = find_entity(state, robot)) battery.update(self->x(), self->y());
    std::vector<RawEvent> events;
    if (watcher) events = watcher->update(state);
    if (camera_watcher) events = camera_watcher->update(state);
    for (const RawEvent& event : events) {
      spdlog::info("{}: event {}", robot, event.text());
      if (Status s = event_writer.write(event); !s) spdlog::warn("{}", s.error().message);
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      have_world = true;
      world_news = true;
      battery_level = battery.level();
    }
    world_seen.notify_all();
    stop_signal.notify_all();  // the state thread: the state may have changed
  }

  // Same pose, descriptors, load and battery (the stamp aside).
  static bool same_state(const DriverState& a, const DriverState& b) {
    bool same = a.pose().x() == b.pose().x() && a.pose().y() == b.pose().y() && a.pose().theta() == b.pose().theta() &&
                a.carrying() == b.carrying() && a.holding() == b.holding() && a.battery() == b.battery() &&
                a.descriptors().size() == b.descriptors().size();
    for (std::size_t i = 0; same && i < a.descriptors().size(); ++i) {
      same = a.descriptors()[i].key() == b.descriptors()[i].key() && a.descriptors()[i].value() == b.descriptors()[i].value();
    }
    return same;
  }

  // Written when it changed, and again kStateRefresh after the last write
  // (agents and the task manager take a driver silent for 2.5 s as gone): an
  // idle robot costs its readers one sample a second. Before the driver topics were
  // per robot every agent read every driver's state, so with N robots an
  // unchanged state written at 10 Hz made 10 N^2 deliveries a second. The thread wakes when a world
  // state arrives (the only input of the state besides goal results, which
  // write it themselves) or when the refresh is due, not at a fixed 10 Hz
  // (docs/performance.md, "Idle wake-ups, session 7"). The topic is
  // transient-local, so late joiners still get the latest.
  void publish_states() {
    std::unique_lock<std::mutex> lock(mutex);
    while (!stopping) {
      world_news = false;
      lock.unlock();
      const auto refresh_at = write_state_if_changed();
      lock.lock();
      stop_signal.wait_until(lock, refresh_at, [&] { return stopping || world_news; });
    }
  }

  // Writes the state the world shows now if it changed (or kStateRefresh
  // after the last write); returns when the next write may be due. A changed
  // state goes out at most every kStatePeriod (world states come at 20 Hz
  // while robots move), unless `at_once` (a goal's result follows it).
  std::chrono::steady_clock::time_point write_state_if_changed(bool at_once = false) {
    double level = 0.0;
    {
      std::lock_guard<std::mutex> lock(mutex);
      level = battery_level;
    }
    const auto now = std::chrono::steady_clock::now();
    const auto world = port.latest();
    if (!world) return now + kStateRefresh;
    const auto& caps = driver->capabilities();
    const auto state = make_driver_state(*world, robot, caps.has_posture, caps.has_arm, level, team);
    if (!state) return now + kStateRefresh;
    std::lock_guard<std::mutex> lock(state_write_mutex);
    if (last_state && same_state(*last_state, *state) && now - last_state_write < kStateRefresh) {
      return last_state_write + kStateRefresh;
    }
    if (!at_once && last_state && now - last_state_write < kStatePeriod) return last_state_write + kStatePeriod;
    if (Status s = state_writer.write(*state); !s) {
      spdlog::warn("{}", s.error().message);
      return now + std::chrono::milliseconds(100);  // try again soon
    }
    last_state = *state;
    last_state_write = now;
    return now + kStateRefresh;
  }

  void agent_gone(const std::string& why) {
    if (driver->running_goal().empty()) return;
    spdlog::warn("{}: its agent is gone ({}); stopping the running goal", robot, why);
    driver->cancel("", "the robot's agent is gone");
  }

  void stop_states() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stopping = true;
    }
    stop_signal.notify_all();
    if (state_thread.joinable()) state_thread.join();
  }

  bool shutdown(std::chrono::milliseconds timeout) {
    if (shut_down) return true;
    if (!driver->shutdown("driver stopping", timeout)) return false;
    shut_down = true;
    return true;
  }

  std::string robot;
  std::string team;  // the formation team the robot belongs to, or ""
  topics::DriverTopics link;  // comuros/driver/<robot>/...
  DdsWorldPort port;
  dds::Writer<DriverFeedback> feedback_writer;
  dds::Writer<DriverState> state_writer;
  std::mutex state_write_mutex;  // the state thread and goal results both write states
  std::optional<DriverState> last_state;
  std::chrono::steady_clock::time_point last_state_write{};
  dds::Writer<RawEvent> event_writer;
  std::unique_ptr<DdsFormationPort> formation_port;  // team members only; outlives the driver
  std::unique_ptr<DdsVisionPort> vision_port;        // perception vlm_check only
  std::unique_ptr<Driver> driver;
  std::optional<FallWatcher> watcher;           // ground truth; reader thread only
  std::optional<CameraWatcher> camera_watcher;  // camera perception; reader thread only
  Battery battery;                     // reader thread only

  std::mutex mutex;
  std::condition_variable world_seen;
  std::condition_variable stop_signal;
  bool have_world = false;
  bool world_news = false;  // a world state arrived since the state thread last looked
  bool stopping = false;
  double battery_level = 1.0;
  bool shut_down = false;
  static constexpr std::chrono::milliseconds kAgentSilence{4000};
  static constexpr std::chrono::milliseconds kStateRefresh{1000};  // an unchanged state is written again after
  static constexpr std::chrono::milliseconds kStatePeriod{100};    // a changed one at most this often
  std::thread state_thread;

  std::unique_ptr<dds::Reader<WorldState>> world_reader;
  std::unique_ptr<dds::Reader<DriverCancel>> cancel_reader;
  std::unique_ptr<dds::Reader<RobotState>> agent_reader;
  std::unique_ptr<GoalReplier> goal_replier;
};

DriverNode::DriverNode(dds::Participant& participant, const scenario::Scenario& scenario, const std::string& robot,
                       NodeOptions options)
    : impl_(std::make_unique<Impl>(participant, scenario, robot, std::move(options))) {}

DriverNode::~DriverNode() = default;

bool DriverNode::wait_for_world(std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->world_seen.wait_for(lock, timeout, [&] { return impl_->have_world; });
}

bool DriverNode::shutdown(std::chrono::milliseconds timeout) { return impl_->shutdown(timeout); }

}  // namespace comuros::driver_sim
