// Named QoS profiles. Writers and readers of one topic take the same profile
// from its TopicDef, so they always match.
#pragma once

#include <chrono>
#include <cstdint>

namespace eprosima::fastdds::dds {
class DataWriterQos;
class DataReaderQos;
}  // namespace eprosima::fastdds::dds

namespace comuros::dds {

enum class Profile {
  kCommand,  // reliable, volatile, keep last `depth` per instance: requests, commands
  kState,    // reliable, transient-local, keep last 1 per instance: what a late joiner needs
  kHistory,  // reliable, transient-local, keep last `depth`: e.g. the recent chat
  kStream,   // best effort, volatile, keep last 1: high-rate samples where only the newest counts
};

struct QosOptions {
  Profile profile = Profile::kCommand;
  int32_t depth = 64;
  // Writers assert liveliness automatically and readers are told (Reader's
  // gone callback) when a writer has been silent for the participant's lease
  // (COMUROS_LEASE_MS or the profile's leaseDuration): one setting decides how
  // soon a dead or cut-off process is noticed, whichever way it is noticed.
  // No topic of topics.h uses it (docs/dds.md, "Gone instances": the lease
  // alone tells, and Fast DDS 2.9.1's writer liveliness flapped after a
  // rediscovery across network namespaces).
  bool liveliness = false;
  // Deadline: every writer promises a sample of each instance at least this
  // often. Readers request none unless they ask (reader.h, Deadline: at least
  // this period, and told when an instance misses it). 0: none. It is
  // a request-offered policy: a writer that offers none (or a longer one) does
  // not match such a reader, so writers outside this facade (Cyclone drivers)
  // must offer it too (docs/dds.md, "Deadlines").
  std::chrono::milliseconds deadline{0};

  static QosOptions command(int32_t depth = 64) { return {Profile::kCommand, depth, false}; }
  static QosOptions state(bool liveliness = false) { return {Profile::kState, 1, liveliness}; }
  static QosOptions history(int32_t depth) { return {Profile::kHistory, depth, false}; }
  static QosOptions stream() { return {Profile::kStream, 1, false}; }
  QosOptions with_deadline(std::chrono::milliseconds period) const {
    QosOptions copy = *this;
    copy.deadline = period;
    return copy;
  }
};
inline constexpr bool kWithLiveliness = true;

// `lease` is the participant's lease (Participant::options().lease). A writer
// offers it and a reader requests it: processes must use the same lease, or
// a writer with a longer one does not match (the reader warns).
void apply(const QosOptions& options, eprosima::fastdds::dds::DataWriterQos& qos, std::chrono::milliseconds lease);
void apply(const QosOptions& options, eprosima::fastdds::dds::DataReaderQos& qos, std::chrono::milliseconds lease);
// A reader's requested deadline: `requested` (0: the topic's own). Refused
// (DdsError naming the topic) when no writer could match it: shorter than
// what the topic's writers offer, or the topic has no deadline at all.
void request_deadline(const char* topic, const QosOptions& options, std::chrono::milliseconds requested,
                      eprosima::fastdds::dds::DataReaderQos& qos);

}  // namespace comuros::dds
