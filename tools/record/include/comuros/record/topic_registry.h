// Every topic of topics.h behind one type-erased interface, so record and
// play can handle "comuros/chat" or "--all" without a switch on types: a
// subscription hands over each sample serialized as CDR, a publication writes
// CDR bytes back as a typed sample with the topic's own QoS.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "comuros/dds/participant.h"
#include "comuros/expected.h"

namespace comuros::record {

using CdrSink = std::function<void(const std::string& topic, std::string cdr)>;

class TopicSubscription {
 public:
  virtual ~TopicSubscription() = default;
};

class TopicPublication {
 public:
  virtual ~TopicPublication() = default;
  // Fails when the bytes are not a sample of this topic's type.
  virtual Status publish(const std::string& cdr) = 0;
  virtual int matched_readers() const = 0;
  virtual bool wait_for_acknowledgments(std::chrono::milliseconds timeout) = 0;
};

struct TopicEntry {
  std::string name;
  std::string type;
  std::function<std::unique_ptr<TopicSubscription>(dds::Participant&, CdrSink)> subscribe;
  std::function<std::unique_ptr<TopicPublication>(dds::Participant&)> publish;
};

// In the order of topics.h, without the per-robot driver topics.
const std::vector<TopicEntry>& all_topics();
// Any topic of the system, a robot's driver topics included; nullptr if none.
const TopicEntry* find_topic(const std::string& name);
// "comuros/chat, comuros/plan, ..." for error messages.
std::string topic_names();

}  // namespace comuros::record
