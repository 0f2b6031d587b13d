// The DataReaderListener behind every Reader: it only notes, in order, which
// writers were lost (liveliness lost, or unmatched when their participant's
// lease expired) or came back (matched again, liveliness regained), warns
// about incompatible QoS, and wakes the reader's loop; the loop thread does
// the work (reader.h). Fast DDS calls it before it stores a sample of a
// writer that comes back, so the loop always sees "back" before that sample.
#pragma once

#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "comuros/dds/instance_writers.h"

namespace comuros::dds {

class ReaderEvents : public eprosima::fastdds::dds::DataReaderListener {
 public:
  ReaderEvents(std::string topic, std::function<void()> wake) : topic_(std::move(topic)), wake_(std::move(wake)) {}

  struct WriterEvent {
    HandleBytes writer;
    bool alive;  // false: lost, true: back
  };
  // Events since the last call, oldest first.
  std::vector<WriterEvent> take_events();

  void on_liveliness_changed(eprosima::fastdds::dds::DataReader* reader,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& status) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override;
  void on_requested_incompatible_qos(eprosima::fastdds::dds::DataReader* reader,
                                     const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override;

 private:
  void push(const eprosima::fastrtps::rtps::InstanceHandle_t& writer, bool alive);

  std::string topic_;
  std::function<void()> wake_;
  std::mutex mutex_;
  std::vector<WriterEvent> events_;
};

HandleBytes handle_bytes(const eprosima::fastrtps::rtps::InstanceHandle_t& handle);

}  // namespace comuros::dds
