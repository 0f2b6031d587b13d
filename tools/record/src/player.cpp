#include "comuros/record/player.h"

#include <algorithm>
#include <map>
#include <memory>
#include <thread>

#include "comuros/record/topic_registry.h"

namespace comuros::record {

namespace {

using Clock = std::chrono::steady_clock;

// Sleeps until `when` in short steps, so a stop request is seen quickly.
bool sleep_until(Clock::time_point when, const std::function<bool()>& stop) {
  while (Clock::now() < when) {
    if (stop()) return false;
    std::this_thread::sleep_for(std::min<Clock::duration>(when - Clock::now(), std::chrono::milliseconds(20)));
  }
  return !stop();
}

}  // namespace

Expected<PlayResult> play(dds::Participant& participant, const Recording& recording, const PlayOptions& options,
                          const std::function<bool()>& stop) {
  if (!(options.rate > 0)) return make_error(ErrorCode::kInvalidArgument, "the rate must be greater than 0");
  std::map<std::string, std::unique_ptr<TopicPublication>> publications;
  for (const Sample& sample : recording.samples) {
    if (publications.count(sample.topic()) != 0) continue;
    const TopicEntry* topic = find_topic(sample.topic());
    if (topic == nullptr) {
      return make_error(ErrorCode::kInvalidArgument, "the recording has samples of '" + sample.topic() +
                                                         "', which is not a topic of this build (topics: " + topic_names() + ")");
    }
    publications[sample.topic()] = topic->publish(participant);
  }
  const auto settle_until = Clock::now() + options.settle;
  const auto all_matched = [&] {
    for (const auto& [name, publication] : publications) {
      if (publication->matched_readers() == 0) return false;
    }
    return true;
  };
  while (!all_matched() && Clock::now() < settle_until && !stop()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  // Matching is seen by the writer first; the reader matches this writer a
  // moment later (one more discovery message), and a volatile sample arriving
  // before that is dropped. A short pause covers that second half.
  if (all_matched()) sleep_until(std::min(settle_until, Clock::now() + std::chrono::milliseconds(200)), stop);

  PlayResult result;
  const auto begin = Clock::now();
  if (recording.samples.empty()) return result;
  const int64_t first_ns = recording.samples.front().offset_ns();
  do {
    const auto round_start = Clock::now();
    for (const Sample& sample : recording.samples) {
      const auto offset = std::chrono::nanoseconds(
          static_cast<int64_t>(static_cast<double>(sample.offset_ns() - first_ns) / options.rate));
      if (!sleep_until(round_start + std::chrono::duration_cast<Clock::duration>(offset), stop)) break;
      if (Status published = publications[sample.topic()]->publish(sample.cdr()); !published) return published.error();
      ++result.published;
    }
    ++result.rounds;
  } while (options.loop && !stop());
  // Reliable readers get the last samples before we go.
  for (auto& [name, publication] : publications) publication->wait_for_acknowledgments(std::chrono::milliseconds(3000));
  result.elapsed = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - begin);
  return result;
}

}  // namespace comuros::record
