#include "comuros/dds/reader_events.h"

#include <algorithm>
#include <chrono>

#include <spdlog/spdlog.h>

namespace comuros::dds {

namespace fdds = eprosima::fastdds::dds;

HandleBytes handle_bytes(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  HandleBytes bytes{};
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = handle.value[i];
  return bytes;
}

bool deadline_miss_is_false(int64_t last_received_unix_ns, int64_t now_unix_ns, std::chrono::nanoseconds period) {
  return now_unix_ns - last_received_unix_ns < period.count() / 2;
}

std::vector<ReaderEvents::WriterEvent> ReaderEvents::take_events() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<WriterEvent> out;
  out.swap(events_);
  return out;
}

std::vector<HandleBytes> ReaderEvents::take_deadline_misses() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<HandleBytes> out;
  out.swap(deadline_misses_);
  return out;
}

void ReaderEvents::on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& status) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Bounded: a reader that stopped draining must not grow this without end.
    if (deadline_misses_.size() < 4096) deadline_misses_.push_back(handle_bytes(status.last_instance_handle));
  }
  if (nudge_) nudge_();
}

void ReaderEvents::push(const eprosima::fastrtps::rtps::InstanceHandle_t& writer, bool alive) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    events_.push_back({handle_bytes(writer), alive, std::chrono::duration_cast<std::chrono::nanoseconds>(now).count()});
  }
  wake_();
}

// Each call reports one writer's change (the counts are reset by the call).
void ReaderEvents::on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& status) {
  if (status.not_alive_count_change > 0) push(status.last_publication_handle, false);
  if (status.alive_count_change > 0) push(status.last_publication_handle, true);
}

// The direction comes from the absolute count (see the header): a concurrent
// get_subscription_matched_status() may already have zeroed current_count_change.
void ReaderEvents::on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) {
  const int32_t before = last_matched_count_;
  last_matched_count_ = status.current_count;
  int32_t change = status.current_count - before;
  if (change == 0) change = status.current_count_change;  // not expected: callbacks change the count by one
  if (change < 0) push(status.last_publication_handle, false);
  if (change > 0) push(status.last_publication_handle, true);
  std::lock_guard<std::mutex> lock(observer_mutex_);  // observe_matches({}) waits for this call
  if (match_observer_) match_observer_();
}

void ReaderEvents::observe_matches(std::function<void()> observer) {
  std::lock_guard<std::mutex> lock(observer_mutex_);
  match_observer_ = std::move(observer);
}

void ReaderEvents::on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& status) {
  // Silent in Fast DDS otherwise: the writer just never matches. The two a deployment can get wrong:
  const char* hint = "";
  switch (status.last_policy_id) {
    case fdds::DEADLINE_QOS_POLICY_ID:
      hint = ": the deadline; the writer offers none or a longer one than this reader asks for (a driver outside "
             "this project must offer its topic's deadline, docs/dds.md \"Deadlines\")";
      break;
    case fdds::LIVELINESS_QOS_POLICY_ID:
      hint = ": liveliness; leases come from COMUROS_LEASE_MS (or the profile's leaseDuration), which must be the "
             "same in every process";
      break;
    default:
      break;
  }
  spdlog::warn("{}: a writer offers QoS this reader cannot accept (policy id {}{})", topic_,
               static_cast<int>(status.last_policy_id), hint);
}

}  // namespace comuros::dds
