#include "bench_dds_baseline.h"

#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <set>
#include <thread>

#include "bench_processes.h"
#include "bench_registry.h"
#include "comuros/bench/peer_topics.h"
#include "comuros/bench/process_usage.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/writer.h"

namespace comuros::cli {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// Which peers answered which assignment id.
class Answers {
 public:
  explicit Answers(dds::Participant& participant)
      : statuses_(participant, bench::kPeerStatus, [this](const TaskStatus& status) {
          std::lock_guard<std::mutex> lock(mutex_);
          answered_[status.assignment_id()].insert(status.robot());
          changed_.notify_all();
        }) {}

  int matched_peers() const { return statuses_.matched_writers(); }
  std::set<std::string> answered(const std::string& id) {
    std::lock_guard<std::mutex> lock(mutex_);
    return answered_[id];
  }
  // Waits until `count` peers answered `id` (or the timeout); true if they did.
  bool wait(const std::string& id, size_t count, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return answered_[id].size() >= count; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, std::set<std::string>> answered_;
  dds::Reader<TaskStatus> statuses_;
};

TaskAssignment assignment_for(const std::string& peer, const std::string& id) {
  TaskAssignment assignment;
  assignment.robot(peer);
  assignment.assignment_id(id);
  assignment.kind(STEP_TASK);
  assignment.task_id(id + "-" + peer);
  assignment.text("go to dock_1");  // as long as a step of the system's dispatch
  return assignment;
}

}  // namespace

Expected<DdsBaseline> measure_dds_baseline(dds::Participant& participant, const std::filesystem::path& log_dir,
                                           const DdsBaselineOptions& options) {
  std::vector<std::string> peers = options.addressed;
  for (int i = 1; i <= options.other_peers; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "peer_%03d", i);
    peers.emplace_back(name);
  }
  Answers answers(participant);
  dds::Writer<TaskAssignment> assignments(participant, bench::kPeerAssignment);
  process::ProcessGroup group(log_dir);
  DdsBaseline figures;
  figures.processes = static_cast<int>(peers.size());

  const auto launch = Clock::now();
  for (const std::string& peer : peers) {
    auto started = group.start({peer, process::executable_dir() / "comuros-bench-peer", {"--name", peer}, options.child_env});
    if (!started) return started.error();
  }
  figures.spawn_ms = ms_between(launch, Clock::now());
  // Discovery: a probe to every peer, sent again every 200 ms to those that
  // have not answered (a volatile sample written before the peer's reader
  // accepted this writer is lost), until all did.
  const std::string probe = "probe";
  for (std::set<std::string> answered; answered.size() < peers.size(); answered = answers.answered(probe)) {
    if (Clock::now() - launch > options.timeout) {
      return make_error(ErrorCode::kTimeout, std::to_string(peers.size() - answered.size()) + " of " +
                                                 std::to_string(peers.size()) + " DDS peers had not answered within " +
                                                 std::to_string(options.timeout.count() / 1000) + " s (logs: " +
                                                 log_dir.string() + ")");
    }
    for (const std::string& peer : peers) {
      if (answered.count(peer) == 0) (void)assignments.write(assignment_for(peer, probe));
    }
    answers.wait(probe, peers.size(), 200ms);
  }
  figures.all_answered_ms = ms_between(launch, Clock::now());

  std::vector<process::Child> measured = group.children();
  measured.insert(measured.end(), options.shared.begin(), options.shared.end());
  auto any_kind = [](const std::string&) { return std::string("all"); };
  std::this_thread::sleep_for(2s);  // as the system's: let the discovery bursts end
  const auto idle_before = cpu_seconds_now(measured);
  const auto idle_start = Clock::now();
  std::this_thread::sleep_for(options.idle_window);
  figures.idle_window_s = ms_between(idle_start, Clock::now()) / 1000.0;
  figures.idle_cpu_percent = cpu_since(measured, idle_before, figures.idle_window_s, any_kind).percent;
  std::vector<double> rss;
  for (const process::Child& child : group.children()) {
    rss.push_back(static_cast<double>(bench::rss_kb(child.pid).value_or(0)) / 1024.0);
  }
  figures.rss_mb = bench::summarize(rss);

  std::vector<double> rounds;
  double cpu_seconds = 0.0;
  for (int round = 0; round < options.rounds; ++round) {
    const std::string id = "round-" + std::to_string(round);
    const auto cpu_before = cpu_seconds_now(measured);
    const auto start = Clock::now();
    for (const std::string& robot : options.addressed) {
      if (Status written = assignments.write(assignment_for(robot, id)); !written) return written.error();
    }
    if (!answers.wait(id, options.addressed.size(), 10s)) {
      return make_error(ErrorCode::kTimeout, "dispatch round " + std::to_string(round) + ": " +
                                                 std::to_string(answers.answered(id).size()) + " of " +
                                                 std::to_string(options.addressed.size()) + " DDS peers answered within 10 s");
    }
    rounds.push_back(ms_between(start, Clock::now()));
    cpu_seconds += cpu_since(measured, cpu_before, 1.0, any_kind).seconds;
    std::this_thread::sleep_for(200ms);  // acknowledgements and heartbeats of the round settle
  }
  figures.dispatch_ms = bench::summarize(rounds);
  figures.dispatch_cpu_ms = options.rounds > 0 ? 1000.0 * cpu_seconds / options.rounds : 0.0;
  group.stop();
  // The system starts next, on the same discovery server: not before every
  // peer's leaving has reached this process (and so the server). A start
  // overlapping 2N+4 departures lost participants to lease expiry at N = 100.
  const auto left_by = Clock::now() + 30s;
  while ((assignments.matched_readers() > 0 || answers.matched_peers() > 0) && Clock::now() < left_by) {
    std::this_thread::sleep_for(50ms);
  }
  return figures;
}

}  // namespace comuros::cli
