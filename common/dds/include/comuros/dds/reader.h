// Typed reader: delivers every valid sample to a callback on its own thread,
// and tells an optional second callback when an instance is gone: disposed or
// unregistered on the wire, or every writer of it lost liveliness or was
// unmatched (participant lease). Fast DDS 2.9.1 does not deliver a sample for
// the latter (instance_writers.h), so the reader works it out itself.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <spdlog/spdlog.h>

#include "comuros/dds/instance_writers.h"
#include "comuros/dds/participant.h"
#include "comuros/dds/reader_events.h"
#include "comuros/dds/reader_loop.h"
#include "comuros/dds/topic.h"
#include "comuros/errors.h"

namespace comuros::dds {

enum class InstanceGone { kDisposed, kNoWriters };

// The first 12 bytes of the writer's GUID: its participant. With DDS-Security
// they are derived from the participant's authenticated certificate subject.
using WriterPrefix = std::array<uint8_t, 12>;

template <typename T>
class Reader {
 public:
  using SampleCallback = std::function<void(const T&)>;
  using IdentifiedSampleCallback = std::function<void(const T&, const WriterPrefix& writer)>;
  // The sample holds (at least) the key fields of the instance that is gone.
  using GoneCallback = std::function<void(const T& key, InstanceGone why)>;

  // Told when an instance (its key fields are in the sample) got no sample for
  // the deadline's period, and again every period while it stays silent; its
  // next sample is delivered as usual. Only for topics with a deadline
  // (QosOptions::deadline, which their writers offer); `period` 0 asks for that
  // one, a longer one is fine, a shorter one is refused (DdsError). A miss
  // Fast DDS reports for an instance heard from within half a period is
  // dropped as false (deadline_miss_is_false).
  using DeadlineCallback = std::function<void(const T& key)>;
  struct Deadline {
    std::chrono::milliseconds period{0};
    DeadlineCallback on_missed;
  };

  // Only the samples whose first string (the key of a TaskAssignment, the
  // client id of a reply) is `equals`: the writers' processes leave the others
  // out, so they are never sent (first_string_filter.h). "" = every sample.
  struct FirstStringFilter {
    std::string equals;
  };

  Reader(Participant& participant, const TopicDef<T>& topic, SampleCallback on_sample, GoneCallback on_gone = {},
         Deadline deadline = {}, FirstStringFilter filter = {})
      : Reader(participant, topic, std::move(on_sample), IdentifiedSampleCallback(), std::move(on_gone),
               std::move(deadline), std::move(filter)) {}
  // The callback also gets the writer's participant (for identity checks).
  Reader(Participant& participant, const TopicDef<T>& topic, IdentifiedSampleCallback on_sample,
         GoneCallback on_gone = {}, Deadline deadline = {}, FirstStringFilter filter = {})
      : Reader(participant, topic, SampleCallback(), std::move(on_sample), std::move(on_gone), std::move(deadline),
               std::move(filter)) {}
  ~Reader() {
    {
      std::lock_guard<std::mutex> lock(loop_mutex_);
      loop_.reset();  // join before the reader goes away
    }
    participant_.subscriber().delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // `observer` runs whenever a writer matched or went away (on a Fast DDS
  // thread: it must not call back into Fast DDS, ReaderEvents::observe_matches).
  void observe_matches(std::function<void()> observer) { events_.observe_matches(std::move(observer)); }

  int matched_writers() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

 private:
  Reader(Participant& participant, const TopicDef<T>& topic, SampleCallback on_plain, IdentifiedSampleCallback on_identified,
         GoneCallback on_gone, Deadline deadline, FirstStringFilter filter)
      : participant_(participant),
        on_plain_sample_(std::move(on_plain)),
        on_identified_sample_(std::move(on_identified)),
        on_gone_(std::move(on_gone)),
        on_deadline_missed_(std::move(deadline.on_missed)),
        topic_(topic.name),
        events_(topic.name, [this] { wake(); }, [this] { nudge(); }) {
    eprosima::fastdds::dds::TypeSupport type(new typename TypeSupportFor<T>::type());
    eprosima::fastdds::dds::DataReaderQos qos = participant.subscriber().get_default_datareader_qos();
    apply(topic.qos, qos, participant.options().lease);
    namespace status = eprosima::fastdds::dds;
    status::StatusMask mask = status::StatusMask::liveliness_changed() << status::StatusMask::subscription_matched()
                                                                       << status::StatusMask::requested_incompatible_qos();
    if (on_deadline_missed_) {
      request_deadline(topic.name.c_str(), topic.qos, deadline.period, qos);  // throws before anything is created
      deadline_period_ = std::chrono::seconds(qos.deadline().period.seconds) +
                         std::chrono::nanoseconds(qos.deadline().period.nanosec);
      mask << status::StatusMask::requested_deadline_missed();
    }
    eprosima::fastdds::dds::TopicDescription* description = &participant.topic(topic.name, type);
    if (!filter.equals.empty()) description = &participant.filtered_topic(topic.name, type, filter.equals);
    reader_ = participant.subscriber().create_datareader(description, qos, &events_, mask);
    if (reader_ == nullptr) throw DdsError(std::string("cannot create a reader for topic ") + topic.name);
    std::lock_guard<std::mutex> lock(loop_mutex_);
    loop_ = std::make_unique<ReaderLoop>(*reader_, [this] { drain(); });
  }
  // Called by the listener on a Fast DDS thread: only wakes the loop.
  void wake() {
    std::lock_guard<std::mutex> lock(loop_mutex_);
    if (loop_) loop_->wake();
  }
  void nudge() {
    std::lock_guard<std::mutex> lock(loop_mutex_);
    if (loop_) loop_->nudge();
  }

  // After the samples were taken: an instance whose sample is in hand is not silent.
  void handle_deadline_misses() {
    const int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::system_clock::now().time_since_epoch())
                            .count();
    for (const HandleBytes& instance : events_.take_deadline_misses()) {
      if (const auto last = last_of_.find(instance); last != last_of_.end()) {
        if (deadline_miss_is_false(last->second.received_unix_ns, now, deadline_period_)) {
          spdlog::debug("{}: ignoring a deadline miss of an instance heard from {} ms ago", topic_,
                        (now - last->second.received_unix_ns) / 1000000);
          continue;
        }
        on_deadline_missed_(last->second.sample);
        continue;
      }
      T key;  // not seen by this reader since its writers were lost: ask the middleware
      eprosima::fastrtps::rtps::InstanceHandle_t handle;
      for (std::size_t i = 0; i < instance.size(); ++i) handle.value[i] = instance[i];
      if (reader_->get_key_value(&key, handle) == ReturnCode_t::RETCODE_OK) on_deadline_missed_(key);
      else spdlog::debug("{}: an instance missed its deadline but its key is unknown", topic_);
    }
  }

  // Lost writers: their instances may be gone. Back: they count again.
  void handle_writer_events() {
    for (const ReaderEvents::WriterEvent& event : events_.take_events()) {
      if (event.alive) {
        if (dead_writers_.erase(event.writer) > 0) spdlog::debug("{}: writer {} matched again", topic_, hex(event.writer));
        continue;
      }
      spdlog::debug("{}: writer {} lost", topic_, hex(event.writer));
      dead_writers_[event.writer] = event.at_unix_ns;
      stale_reported_.erase(event.writer);
      for (const HandleBytes& instance : writers_.writer_lost(event.writer)) {
        const auto last = last_of_.find(instance);
        if (last == last_of_.end()) continue;
        const T key = last->second.sample;
        last_of_.erase(last);
        if (on_gone_) on_gone_(key, InstanceGone::kNoWriters);
      }
    }
  }

  static std::string hex(const HandleBytes& bytes) {
    static constexpr char kDigits[] = "0123456789abcdef";
    std::string out;
    for (uint8_t b : bytes) {
      out += kDigits[b >> 4];
      out += kDigits[b & 15];
    }
    return out;
  }

  static int64_t unix_ns(const eprosima::fastrtps::rtps::Time_t& time) {
    return static_cast<int64_t>(time.seconds()) * 1000000000 + static_cast<int64_t>(time.nanosec());
  }

  void drain() {
    handle_writer_events();
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      const HandleBytes instance = handle_bytes(info.instance_handle);
      if (info.valid_data) {
        const HandleBytes writer = handle_bytes(info.publication_handle);
        if (!dead_writers_.empty() && dead_writers_.count(writer) > 0) {
          handle_writer_events();  // it may have come back just before this sample
          // Fast DDS 2.9 hands over samples it held back (waiting for a lost
          // earlier one) when it drops their writer: old news from a writer
          // already reported gone, which must not bring it back. Only samples
          // received before the loss are that: Fast DDS takes nothing from an
          // unmatched writer, so a later one proves it was matched again, even
          // if its "back" event has not been seen yet (or was never told).
          if (const auto dead = dead_writers_.find(writer); dead != dead_writers_.end()) {
            if (unix_ns(info.reception_timestamp) <= dead->second) {
              if (stale_reported_.insert(writer).second) {
                spdlog::debug("{}: dropping samples of lost writer {} (received {} ns before its loss)", topic_,
                              hex(writer), dead->second - unix_ns(info.reception_timestamp));
              }
              continue;
            }
            spdlog::debug("{}: writer {} is back (a sample received after its loss)", topic_, hex(writer));
            dead_writers_.erase(dead);
          }
        }
        if (on_gone_) writers_.wrote(instance, writer);
        if (on_gone_ || on_deadline_missed_) last_of_[instance] = {sample, unix_ns(info.reception_timestamp)};
        if (on_plain_sample_) on_plain_sample_(sample);
        if (on_identified_sample_) {
          WriterPrefix participant{};
          const auto& prefix = info.sample_identity.writer_guid().guidPrefix.value;
          std::copy(std::begin(prefix), std::end(prefix), participant.begin());
          on_identified_sample_(sample, participant);
        }
      } else if (on_gone_) {
        writers_.forget(instance);
        last_of_.erase(instance);
        T key;
        if (reader_->get_key_value(&key, info.instance_handle) == ReturnCode_t::RETCODE_OK) {
          on_gone_(key, info.instance_state == eprosima::fastdds::dds::NOT_ALIVE_DISPOSED_INSTANCE_STATE
                            ? InstanceGone::kDisposed
                            : InstanceGone::kNoWriters);
        }
      }
    }
    if (on_deadline_missed_) handle_deadline_misses();
  }

  Participant& participant_;
  SampleCallback on_plain_sample_;
  IdentifiedSampleCallback on_identified_sample_;
  GoneCallback on_gone_;
  DeadlineCallback on_deadline_missed_;
  // Only touched on the loop's thread.
  InstanceWriters writers_;
  struct LastSample {
    T sample;                  // the key for on_gone_ and on_deadline_missed_
    int64_t received_unix_ns;  // tells a false deadline miss (deadline_miss_is_false)
  };
  std::map<HandleBytes, LastSample> last_of_;  // instance -> its last sample
  std::chrono::nanoseconds deadline_period_{0};
  std::map<HandleBytes, int64_t> dead_writers_;  // lost and not back yet -> when lost (unix ns)
  std::set<HandleBytes> stale_reported_;          // lost writers whose dropped samples were logged
  std::string topic_;
  ReaderEvents events_;               // outlives reader_ (deleted in the destructor)
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::mutex loop_mutex_;
  std::unique_ptr<ReaderLoop> loop_;
};

}  // namespace comuros::dds
