#include "comuros/dds/writer_events.h"

namespace comuros::dds {

void WriterEvents::observe_matches(std::function<void()> observer) {
  std::lock_guard<std::mutex> lock(mutex_);
  observer_ = std::move(observer);
}

void WriterEvents::on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                                          const eprosima::fastdds::dds::PublicationMatchedStatus&) {
  // Under the lock, so that observe_matches({}) returns only once no call is
  // in flight (an observer's owner may go away right after).
  std::lock_guard<std::mutex> lock(mutex_);
  if (observer_) observer_();
}

}  // namespace comuros::dds
