// The world simulation on DDS: steps a World at a fixed simulated rate,
// publishes comuros/world/state every step while something happens (and every
// `idle_state_period` while nothing does), and serves comuros/world/command.
// comuros-world-sim is this node plus a Service; tests run it in-process.
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "comuros/dds/participant.h"
#include "comuros/dds/types.h"
#include "comuros/scenario/scenario.h"
#include "comuros/world/world.h"

namespace comuros::world {

inline constexpr double kStepSeconds = 0.05;  // simulated
inline constexpr std::chrono::milliseconds kSnapshotPeriod{100};  // wall time

class WorldNode {
 public:
  // time_scale > 0: simulated seconds per wall second.
  // `snapshot` non-empty: the world starts from that file when it exists
  // (a restart) and keeps it up to date (snapshot_file.h) every
  // kSnapshotPeriod; throws ConfigError when the file is unreadable or of
  // another world.
  // While no robot acts, no command arrived and nothing changed, the state
  // (every driver reads all of it) is written only every `idle_state_period`
  // of wall time: an idle team then costs its drivers nothing. The state
  // still carries the sim time.
  WorldNode(dds::Participant& participant, const scenario::Scenario& scenario, double time_scale,
            std::filesystem::path snapshot = {},
            std::chrono::milliseconds idle_state_period = std::chrono::milliseconds(1000));
  ~WorldNode();  // stops the loop, ends running operations with "world simulation stopping"
  WorldNode(const WorldNode&) = delete;
  WorldNode& operator=(const WorldNode&) = delete;

  double time_scale() const { return time_scale_; }
  // Runs `fn` on the world under the node's lock (for tests and diagnostics).
  // An idle loop is woken, so a change made here is published at once.
  template <typename Fn>
  auto with_world(Fn&& fn) {
    struct Wake {
      WorldNode& node;
      ~Wake() { node.wake_.notify_all(); }
    } wake{*this};
    std::lock_guard<std::mutex> lock(mutex_);
    catch_up_idle();
    node_touched_ = true;
    return fn(world_);
  }

 private:
  struct Impl;
  void loop();
  void deliver_finished(std::unique_lock<std::mutex>& lock);
  // Steps the simulated time an idle loop slept through, before anything
  // changes the world (under mutex_; a no-op unless the loop is idle).
  void catch_up_idle();

  double time_scale_;
  std::chrono::milliseconds idle_state_period_;
  std::filesystem::path snapshot_file_;
  std::mutex mutex_;
  bool commanded_ = false;  // a command arrived since the last state written (under mutex_)
  bool node_touched_ = false;  // with_world ran since the loop last looked (under mutex_)
  std::condition_variable wake_;  // an idle loop waits on it: commands, with_world and the stop notify it
  // While the loop waits idle: its next tick was due at idle_next_tick_ (under mutex_).
  std::optional<std::chrono::steady_clock::time_point> idle_next_tick_;
  std::chrono::steady_clock::duration tick_period_{};
  int steps_per_tick_ = 1;
  World world_;
  std::unique_ptr<Impl> impl_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

// Conversion used by the node (and tests).
Command to_command(const WorldCommand& request);

}  // namespace comuros::world
