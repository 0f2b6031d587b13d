#include "comuros/world/node.h"

#include <chrono>
#include <cmath>
#include <optional>

#include <spdlog/spdlog.h>

#include "comuros/dds/request_reply.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/errors.h"
#include "comuros/world/local_world.h"
#include "comuros/world/snapshot_file.h"

namespace comuros::world {

Command to_command(const WorldCommand& request) {
  Command command;
  command.robot = request.robot();
  switch (request.op()) {
    // A move with an object is a push: the arm slides that object to (x, y).
    case WORLD_MOVE_TO: command.op = request.object().empty() ? Op::kMoveTo : Op::kPush; break;
    case WORLD_HALT: command.op = Op::kHalt; break;
    case WORLD_SET_POSTURE: command.op = Op::kSetPosture; break;
    case WORLD_PICK: command.op = Op::kPick; break;
    case WORLD_PLACE_ON: command.op = Op::kPlaceOn; break;
    case WORLD_LOOK: command.op = Op::kLook; break;
  }
  command.x = request.x();
  command.y = request.y();
  command.stop_distance = request.stop_distance();
  command.speed_mps = request.speed_mps();
  command.object = request.object();
  command.target = request.target();
  command.posture = request.posture();
  return command;
}

struct WorldNode::Impl {
  using WorldReplier = dds::Replier<WorldCommand, WorldReply>;
  Impl(dds::Participant& participant, WorldNode& node)
      : state_writer(participant, topics::kWorldState),
        replier(participant, topics::kWorldCommand, topics::kWorldReply,
                [&node](const WorldCommand& request, WorldReplier::Reply reply) {
                  std::unique_lock<std::mutex> lock(node.mutex_);
                  node.catch_up_idle();  // the command starts at the right simulated time
                  node.commanded_ = true;
                  node.wake_.notify_all();
                  node.world_.command(to_command(request), [reply](const OpResult& result) {
                    WorldReply out;
                    out.ok(result.ok);
                    out.error(result.error);
                    for (const Entity& entity : result.seen) out.seen().push_back(to_entity_state(entity));
                    reply(out);
                  });
                  node.deliver_finished(lock);
                }) {}

  dds::Writer<WorldState> state_writer;
  WorldReplier replier;
};

WorldNode::WorldNode(dds::Participant& participant, const scenario::Scenario& scenario, double time_scale,
                     std::filesystem::path snapshot, std::chrono::milliseconds idle_state_period)
    : time_scale_(time_scale),
      idle_state_period_(idle_state_period),
      snapshot_file_(std::move(snapshot)),
      world_(scenario) {
  if (!(time_scale_ > 0.0)) time_scale_ = 1.0;
  if (!snapshot_file_.empty()) {
    std::error_code ignored;  // a missing folder is reported by the first save
    if (snapshot_file_.has_parent_path()) std::filesystem::create_directories(snapshot_file_.parent_path(), ignored);
    auto loaded = load_snapshot(snapshot_file_);
    if (!loaded) throw ConfigError(loaded.error().message);
    if (*loaded) {
      if (Status restored = world_.restore(**loaded); !restored) {
        throw ConfigError(restored.error().message + " (" + snapshot_file_.string() + "; delete it to start afresh)");
      }
      spdlog::warn("world {} restarted from its snapshot {} (t={} s)", world_.name(), snapshot_file_.string(),
                   format_m(world_.sim_time()));
    }
  }
  impl_ = std::make_unique<Impl>(participant, *this);
  thread_ = std::thread([this] { loop(); });
}

WorldNode::~WorldNode() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  {
    std::unique_lock<std::mutex> lock(mutex_);
    world_.abort_all("world simulation stopping");
    deliver_finished(lock);
  }
  impl_.reset();
}

// Called with the lock held; answers outside it (the reply writes may take a moment).
void WorldNode::deliver_finished(std::unique_lock<std::mutex>& lock) {
  auto finished = world_.take_finished();
  auto notes = world_.take_notes();
  // An operation's effect is in the snapshot before its requester hears it is done.
  std::optional<World::Snapshot> snapshot;
  if (!snapshot_file_.empty() && !finished.empty()) snapshot = world_.snapshot();
  lock.unlock();
  if (snapshot) {
    if (Status saved = save_snapshot(snapshot_file_, *snapshot); !saved) spdlog::warn("{}", saved.error().message);
  }
  for (const std::string& note : notes) spdlog::info("{}", note);
  for (auto& [done, result] : finished) done(result);
  lock.lock();
}

// Simulated time an idle world catches up in one go (beyond it the world
// was not idle but stalled, and drops the time as a busy one does).
constexpr std::chrono::seconds kMaxCatchUp{30};

void WorldNode::catch_up_idle() {
  if (!idle_next_tick_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now > *idle_next_tick_) {
    const auto behind = std::min<std::chrono::steady_clock::duration>(now - *idle_next_tick_, kMaxCatchUp);
    const auto missed = behind / tick_period_;
    // Nothing acts while idle: these steps only advance the simulated time
    // (and fire a timed disruption that is due).
    for (int64_t i = 0; i < missed * steps_per_tick_; ++i) world_.step(kStepSeconds);
    *idle_next_tick_ += missed * tick_period_;
  }
}

// A busy world steps every tick of wall time. A quiet one (no robot acting,
// no command, nothing changed since the state it last wrote) sleeps until
// its next idle state write, a command, a with_world call or a timed
// disruption's moment, then steps the simulated time it slept through
// (catch_up_idle, also run by a command before it changes the world). It
// woke 20 times a second (50 at time scale 10) for nothing before
// (docs/performance.md, "Idle wake-ups, session 7"). What it writes, and
// when, is what the fixed-rate loop wrote: every step while busy, every
// `idle_state_period_` while idle.
void WorldNode::loop() {
  using clock = std::chrono::steady_clock;
  // Several simulated steps per wall tick only when one step would be shorter than 2 ms (scale > 25).
  const double step_wall_s = kStepSeconds / time_scale_;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    steps_per_tick_ = std::max(1, static_cast<int>(std::ceil(0.002 / step_wall_s - 1e-9)));
    tick_period_ = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(step_wall_s * steps_per_tick_));
  }
  const auto period = tick_period_;
  const int steps_per_tick = steps_per_tick_;
  auto next = clock::now();
  auto next_snapshot = next;
  std::vector<EntityState> last_written;
  auto last_write = clock::time_point{};
  while (!stopping_) {
    std::optional<World::Snapshot> snapshot;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      for (int i = 0; i < steps_per_tick; ++i) world_.step(kStepSeconds);
      std::vector<EntityState> entities;
      for (const Entity& entity : world_.entities()) entities.push_back(to_entity_state(entity));
      const auto now = clock::now();
      const bool busy = commanded_ || world_.any_activity() || entities != last_written;
      node_touched_ = false;
      if (busy || now - last_write >= idle_state_period_) {
        WorldState state;
        state.world(world_.name());
        state.sim_time(world_.sim_time());
        state.time_scale(time_scale_);
        state.entities(entities);
        // Publish the state first, so a driver answered below already sees it.
        if (Status written = impl_->state_writer.write(state); !written) {
          spdlog::warn("{}", written.error().message);
        } else {
          last_written = std::move(entities);
          last_write = now;
          commanded_ = false;
        }
        // Saved with the states, so an idle world does not rewrite its file every 100 ms.
        if (!snapshot_file_.empty() && now >= next_snapshot) {
          snapshot = world_.snapshot();
          next_snapshot = now + kSnapshotPeriod;
        }
      }
      deliver_finished(lock);
      next += period;
      // Quiet: nothing acted or changed this tick, and no command came in
      // meanwhile (a snapshot taken this tick is saved first, below).
      if (!busy && !snapshot && !commanded_ && !node_touched_ && !world_.any_activity() && !stopping_) {
        auto until = last_write + idle_state_period_;
        if (const auto at = world_.next_timed_disruption(); at && *at > world_.sim_time()) {
          const auto wall = std::chrono::duration_cast<clock::duration>(
              std::chrono::duration<double>((*at - world_.sim_time()) / time_scale_));
          until = std::min(until, clock::now() + wall);
        }
        if (until > next) {
          idle_next_tick_ = next;
          wake_.wait_until(lock, until, [&] { return stopping_.load() || commanded_ || node_touched_; });
          catch_up_idle();
          next = *idle_next_tick_;
          idle_next_tick_.reset();
        }
      }
    }
    if (snapshot) {
      if (Status saved = save_snapshot(snapshot_file_, *snapshot); !saved) spdlog::warn("{}", saved.error().message);
    }
    const auto now = clock::now();
    if (next < now - std::chrono::milliseconds(200)) next = now;  // fell far behind: do not race to catch up
    std::this_thread::sleep_until(next);
  }
}

}  // namespace comuros::world
