#include "comuros/record/topic_registry.h"

#include <cstring>
#include <deque>
#include <mutex>
#include <optional>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/errors.h"

namespace comuros::record {

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

template <typename T>
std::string to_cdr(const T& sample) {
  typename dds::TypeSupportFor<T>::type support;
  T copy = sample;  // the generated API takes non-const pointers
  SerializedPayload_t payload(support.getSerializedSizeProvider(&copy)());
  if (!support.serialize(&copy, &payload)) throw DdsError("cannot serialize a " + std::string(support.getName()));
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

template <typename T>
Expected<T> from_cdr(const std::string& bytes, const std::string& topic) {
  typename dds::TypeSupportFor<T>::type support;
  SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  T sample;
  if (!support.deserialize(&payload, &sample)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "a recorded sample of " + topic + " is not a valid " + std::string(support.getName()));
  }
  return sample;
}

template <typename T>
class TypedSubscription : public TopicSubscription {
 public:
  TypedSubscription(dds::Participant& participant, const dds::TopicDef<T>& topic, CdrSink sink)
      : reader_(participant, topic, [name = std::string(topic.name), sink = std::move(sink)](const T& sample) {
          sink(name, to_cdr(sample));
        }) {}

 private:
  dds::Reader<T> reader_;
};

template <typename T>
class TypedPublication : public TopicPublication {
 public:
  TypedPublication(dds::Participant& participant, const dds::TopicDef<T>& topic)
      : topic_(topic.name), writer_(participant, topic) {}

  Status publish(const std::string& cdr) override {
    auto sample = from_cdr<T>(cdr, topic_);
    if (!sample) return sample.error();
    return writer_.write(*sample);
  }
  int matched_readers() const override { return writer_.matched_readers(); }
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) override {
    return writer_.wait_for_acknowledgments(timeout);
  }

 private:
  std::string topic_;
  dds::Writer<T> writer_;
};

template <typename T>
TopicEntry entry(const dds::TopicDef<T>& topic) {
  typename dds::TypeSupportFor<T>::type support;
  return TopicEntry{
      topic.name, support.getName(),
      [topic](dds::Participant& participant, CdrSink sink) -> std::unique_ptr<TopicSubscription> {
        return std::make_unique<TypedSubscription<T>>(participant, topic, std::move(sink));
      },
      [topic](dds::Participant& participant) -> std::unique_ptr<TopicPublication> {
        return std::make_unique<TypedPublication<T>>(participant, topic);
      }};
}

// The entry of one robot's driver topic ("comuros/driver/<robot>/goal", ...), or none.
std::optional<TopicEntry> driver_entry(const std::string& name) {
  const std::string robot = topics::driver_topic_robot(name);
  if (robot.empty()) return std::nullopt;
  const topics::DriverTopics link = topics::driver_topics(robot);
  if (name == link.goal.name) return entry(link.goal);
  if (name == link.feedback.name) return entry(link.feedback);
  if (name == link.result.name) return entry(link.result);
  if (name == link.cancel.name) return entry(link.cancel);
  if (name == link.state.name) return entry(link.state);
  if (name == link.agent.name) return entry(link.agent);
  return std::nullopt;
}

}  // namespace

const std::vector<TopicEntry>& all_topics() {
  // One entry per TopicDef of topics.h (a topic added there must be added
  // here to be recordable); the per-robot driver topics come from find_topic.
  static const std::vector<TopicEntry> entries{
      entry(topics::kChat),           entry(topics::kUserCommand),    entry(topics::kPlan),
      entry(topics::kTaskAssignment), entry(topics::kTaskStatus),     entry(topics::kRobotState),
      entry(topics::kServiceStatus),  entry(topics::kRawEvent),       entry(topics::kClassifiedEvent),
      entry(topics::kLlmRequest),     entry(topics::kLlmReply),       entry(topics::kFormationState),
      entry(topics::kWorldState),     entry(topics::kWorldCommand),   entry(topics::kWorldReply)};
  return entries;
}

const TopicEntry* find_topic(const std::string& name) {
  for (const TopicEntry& topic : all_topics()) {
    if (topic.name == name) return &topic;
  }
  // Driver topics, made on first use and kept (a deque: the pointers stay valid).
  static std::mutex mutex;
  static std::deque<TopicEntry> driver_entries;
  std::lock_guard<std::mutex> lock(mutex);
  for (const TopicEntry& topic : driver_entries) {
    if (topic.name == name) return &topic;
  }
  auto made = driver_entry(name);
  if (!made) return nullptr;
  driver_entries.push_back(std::move(*made));
  return &driver_entries.back();
}

std::string topic_names() {
  std::string names;
  for (const TopicEntry& topic : all_topics()) names += (names.empty() ? "" : ", ") + topic.name;
  return names + ", comuros/driver/<robot>/{goal,feedback,result,cancel,state,agent}";
}

}  // namespace comuros::record
