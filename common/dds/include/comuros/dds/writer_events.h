// A writer's listener: tells an observer when the writer's set of matched
// readers changed (a reader appeared or went away), so that a waiting
// requester re-checks its repliers when something happened instead of
// polling the matched counts.
#pragma once

#include <functional>
#include <mutex>

#include <fastdds/dds/publisher/DataWriterListener.hpp>

namespace comuros::dds {

class WriterEvents : public eprosima::fastdds::dds::DataWriterListener {
 public:
  // Called on a Fast DDS discovery thread, which holds Fast DDS's locks: the
  // observer must not call back into Fast DDS (no matched counts, no writes)
  // and must not wait for a thread that does. An empty observer stops the
  // calls; it returns once none is in flight.
  void observe_matches(std::function<void()> observer);

  void on_publication_matched(eprosima::fastdds::dds::DataWriter* writer,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override;

 private:
  std::mutex mutex_;
  std::function<void()> observer_;
};

}  // namespace comuros::dds
