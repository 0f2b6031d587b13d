// The DataReaderListener behind every Reader: it only notes, in order, which
// writers were lost (liveliness lost, or unmatched when their participant's
// lease expired) or came back (matched again, liveliness regained), warns
// about incompatible QoS, and wakes the reader's loop; the loop thread does
// the work (reader.h).
//
// Whether a match callback is a match or an unmatch is read from the change
// of the absolute `current_count`, not from `current_count_change`: Fast DDS
// 2.9.1 hands the listener its live status, and any thread calling
// get_subscription_matched_status() meanwhile (Reader::matched_writers(),
// read by a waiting Requester) resets the change to 0, so a rematch
// looked like no change and a writer stayed "lost" for good.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "comuros/dds/instance_writers.h"

namespace comuros::dds {

class ReaderEvents : public eprosima::fastdds::dds::DataReaderListener {
 public:
  ReaderEvents(std::string topic, std::function<void()> wake, std::function<void()> nudge = {})
      : topic_(std::move(topic)), wake_(std::move(wake)), nudge_(std::move(nudge)) {}

  struct WriterEvent {
    HandleBytes writer;
    bool alive;          // false: lost, true: back
    int64_t at_unix_ns;  // when the listener heard of it (system clock, as Fast DDS's reception timestamps)
  };
  // Events since the last call, oldest first.
  std::vector<WriterEvent> take_events();
  // Instances that missed the requested deadline since the last call, oldest
  // first. Fast DDS repeats a miss every period while an instance stays silent.
  std::vector<HandleBytes> take_deadline_misses();
  // `observer` runs on every match or unmatch, on the Fast DDS thread that
  // reports it (it must not call back into Fast DDS: WriterEvents::observe_matches).
  // An empty observer stops the calls; it returns once none is in flight.
  void observe_matches(std::function<void()> observer);

  void on_liveliness_changed(eprosima::fastdds::dds::DataReader* reader,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& status) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override;
  void on_requested_incompatible_qos(eprosima::fastdds::dds::DataReader* reader,
                                     const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override;
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader* reader,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) override;

 private:
  void push(const eprosima::fastrtps::rtps::InstanceHandle_t& writer, bool alive);
  // Match callbacks of one reader come one at a time (Fast DDS's discovery
  // holds the participant's mutex), so consecutive counts differ by one.
  int32_t last_matched_count_ = 0;

  std::string topic_;
  std::function<void()> wake_;
  std::function<void()> nudge_;  // drain soon, without the writer-event window (deadline misses)
  std::mutex mutex_;
  std::vector<WriterEvent> events_;
  std::vector<HandleBytes> deadline_misses_;
  std::mutex observer_mutex_;
  std::function<void()> match_observer_;  // under observer_mutex_, held while it runs
};

HandleBytes handle_bytes(const eprosima::fastrtps::rtps::InstanceHandle_t& handle);

// Whether a deadline miss Fast DDS reported is false: the instance's last
// sample came less than half a period before. Fast DDS 2.9 can fire the
// reader's deadline timer for an instance that just got its first sample
// (the timer armed at the reader's creation races the reschedule), which
// would tell a user "robot silent" about one that publishes at 20 Hz. A real
// miss comes after a whole period of silence (repeats after whole periods),
// so half a period leaves room for timer jitter either way.
bool deadline_miss_is_false(int64_t last_received_unix_ns, int64_t now_unix_ns, std::chrono::nanoseconds period);

}  // namespace comuros::dds
