#include "bench_round_trip.h"

#include <condition_variable>
#include <mutex>

#include "comuros/dds/reader.h"
#include "comuros/dds/writer.h"

namespace comuros::cli {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

Expected<std::vector<double>> measure_round_trips(dds::Participant& participant, process::ProcessGroup& group,
                                                  const std::map<std::string, std::string>& child_env, int count) {
  std::mutex mutex;
  std::condition_variable arrived;
  std::string last_id;
  dds::Writer<UserCommand> ping(participant, kBenchPing);
  dds::Reader<UserCommand> pong(participant, kBenchPong, [&](const UserCommand& sample) {
    std::lock_guard<std::mutex> lock(mutex);
    last_id = sample.id();
    arrived.notify_all();
  });
  auto echo = group.start({"dds-echo", process::executable_dir() / "comuros", {"bench", "dds-echo"}, child_env});
  if (!echo) return echo.error();
  const auto until = Clock::now() + 20s;
  while (!ping.wait_for_readers(1, 100ms) || pong.matched_writers() == 0) {
    if (Clock::now() >= until) return make_error(ErrorCode::kTimeout, "the DDS echo process did not match within 20 s");
  }
  UserCommand sample;
  sample.kind(COMMAND_SAY);
  sample.source("bench");
  sample.text("ping");  // a short command, like the pipeline's
  std::vector<double> trips;
  for (int i = -20; i < count; ++i) {  // the first 20 warm up
    const std::string id = "ping-" + std::to_string(i);
    sample.id(id);
    const auto start = Clock::now();
    if (Status written = ping.write(sample); !written) return written.error();
    std::unique_lock<std::mutex> lock(mutex);
    // Matching is not symmetric: the echo's reader may accept our writer a
    // moment after our writer saw it, and a (volatile) ping in between is
    // lost. A warm-up ping is sent again; a measured one must come back.
    for (int tries = i < 0 ? 5 : 1; !arrived.wait_for(lock, 2s, [&] { return last_id == id; });) {
      if (--tries == 0) return make_error(ErrorCode::kTimeout, "ping " + id + " was not echoed within 2 s");
      lock.unlock();
      if (Status written = ping.write(sample); !written) return written.error();
      lock.lock();
    }
    if (i >= 0) trips.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
  }
  return trips;
}

}  // namespace comuros::cli
