// The thread behind every Reader: waits on a WaitSet (never in a listener, so
// slow callbacks do not stall the middleware) and drains the reader.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>

namespace eprosima::fastdds::dds {
class DataReader;
}

namespace comuros::dds {

class ReaderLoop {
 public:
  // After a writer event (wake()), how long the loop keeps draining every
  // kWriterEventPoll although nothing triggered, and how often (see run()).
  // COMUROS_READER_EVENT_WINDOW_MS overrides the window (0: none), for
  // diagnosing missed triggers (docs/dds.md).
  static constexpr std::chrono::milliseconds kWriterEventWindow{3000};
  static constexpr std::chrono::milliseconds kWriterEventPoll{200};
  static std::chrono::milliseconds writer_event_window();  // kWriterEventWindow unless overridden
  // Outside that window the loop still drains once this long after its last
  // wake-up: a last resort that bounds how long a sample whose trigger was lost
  // (never seen so far) could sit unread. 0.1 wake-ups a second per reader.
  static constexpr std::chrono::milliseconds kSafetyDrain{10000};

  // `drain` is called on the loop's thread when data is available,
  // when wake() or nudge() was called, during the window after a wake(), and every kSafetyDrain when idle.
  ReaderLoop(eprosima::fastdds::dds::DataReader& reader, std::function<void()> drain);
  ~ReaderLoop();  // stops and joins
  // A writer of this reader was matched, unmatched, lost or regained (any
  // thread): drain now, and keep draining for kWriterEventWindow.
  void wake() { wake_.set_trigger_value(true); }
  // Drain now, once (no window): for events that are not about writers (deadline misses).
  void nudge() { nudge_.set_trigger_value(true); }
  // Drains that found unread samples although no data-available trigger had
  // fired (in the window after a writer event: debug log; by the safety drain: warning).
  uint64_t untriggered_drains() const { return untriggered_drains_; }
  ReaderLoop(const ReaderLoop&) = delete;
  ReaderLoop& operator=(const ReaderLoop&) = delete;

 private:
  void run();

  eprosima::fastdds::dds::DataReader& reader_;
  std::function<void()> drain_;
  eprosima::fastdds::dds::WaitSet waitset_;
  eprosima::fastdds::dds::GuardCondition stop_;
  eprosima::fastdds::dds::GuardCondition wake_;
  eprosima::fastdds::dds::GuardCondition nudge_;
  std::atomic<bool> stopping_{false};
  std::atomic<uint64_t> untriggered_drains_{0};
  std::thread thread_;
};

}  // namespace comuros::dds
