// Subscribes to the chosen topics and appends every sample, with its receive
// time, to a recording. Readers use each topic's own QoS (topics.h), so state
// topics (transient-local) also bring the current state at start.
#pragma once

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "comuros/dds/participant.h"
#include "comuros/record/recording_file.h"
#include "comuros/record/topic_registry.h"

namespace comuros::record {

class Recorder {
 public:
  // Writes the header at once; samples flow from the moment this returns.
  static Expected<std::unique_ptr<Recorder>> start(dds::Participant& participant, const std::vector<const TopicEntry*>& topics,
                                                   const std::filesystem::path& file);
  ~Recorder();  // stops the readers before the file is closed

  size_t samples() const { return writer_->samples(); }
  std::map<std::string, size_t> counts() const;
  // The first write error, if any (recording goes on with the next sample).
  std::string error() const;

 private:
  Recorder() = default;
  void on_sample(const std::string& topic, std::string cdr);

  std::chrono::steady_clock::time_point start_;
  std::unique_ptr<RecordingWriter> writer_;
  std::vector<std::unique_ptr<TopicSubscription>> subscriptions_;
  mutable std::mutex mutex_;
  std::map<std::string, size_t> counts_;
  std::string error_;
};

// "--topics a,b" or "--all" → the entries, or an error naming the unknown topic.
Expected<std::vector<const TopicEntry*>> select_topics(const std::vector<std::string>& names, bool all);

}  // namespace comuros::record
