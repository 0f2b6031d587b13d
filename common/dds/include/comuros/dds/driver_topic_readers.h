// One driver topic (goals, results, cancels, ...) of several robots, for the
// tools and tests that watch a whole team: a robot's agent and driver read
// only their own robot's topics (topics::driver_topics).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"

namespace comuros::dds {

template <typename T>
class DriverTopicReaders {
 public:
  using Which = TopicDef<T> topics::DriverTopics::*;

  // `which` picks the topic, e.g. &topics::DriverTopics::goal. Throws
  // ConfigError for a robot name that cannot name a topic.
  DriverTopicReaders(Participant& participant, const std::vector<std::string>& robots, Which which,
                     std::function<void(const T&)> on_sample) {
    for (const std::string& robot : robots) {
      readers_.push_back(std::make_unique<Reader<T>>(participant, topics::driver_topics(robot).*which, on_sample));
    }
  }

  int matched_writers() const {
    int matched = 0;
    for (const auto& reader : readers_) matched += reader->matched_writers();
    return matched;
  }

 private:
  std::vector<std::unique_ptr<Reader<T>>> readers_;
};

}  // namespace comuros::dds
