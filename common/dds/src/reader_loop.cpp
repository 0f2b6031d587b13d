#include "comuros/dds/reader_loop.h"

#include <algorithm>

#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TopicDescription.hpp>
#include <spdlog/spdlog.h>

#include "comuros/env.h"

namespace comuros::dds {

namespace fdds = eprosima::fastdds::dds;

std::chrono::milliseconds ReaderLoop::writer_event_window() {
  static const std::chrono::milliseconds window(
      env::integer("COMUROS_READER_EVENT_WINDOW_MS", kWriterEventWindow.count(), 0, 600000));
  return window;
}

ReaderLoop::ReaderLoop(fdds::DataReader& reader, std::function<void()> drain)
    : reader_(reader), drain_(std::move(drain)) {
  fdds::StatusCondition& condition = reader_.get_statuscondition();
  condition.set_enabled_statuses(fdds::StatusMask::data_available());
  waitset_.attach_condition(condition);
  waitset_.attach_condition(stop_);
  waitset_.attach_condition(wake_);
  waitset_.attach_condition(nudge_);
  thread_ = std::thread([this] { run(); });
}

ReaderLoop::~ReaderLoop() {
  stopping_ = true;
  stop_.set_trigger_value(true);
  if (thread_.joinable()) thread_.join();
  waitset_.detach_condition(nudge_);
  waitset_.detach_condition(wake_);
  waitset_.detach_condition(stop_);
  waitset_.detach_condition(reader_.get_statuscondition());
}

// Idle, the loop sleeps until something triggers: no periodic drain (it was
// every 200 ms per reader, 5 wake-ups a second per reader of every process;
// docs/performance.md, "Idle wake-ups, session 7"). Data available wakes it
// (Fast DDS sets the trigger after each new sample is in the history, and
// take resets it before looking, so a sample that arrives during a drain
// wakes the next wait). The exception is the time around a writer's match or
// unmatch: Fast DDS 2.9 can hand over samples then without a data-available
// trigger (held back behind a lost sample when their writer is dropped), and
// with no bounded wait at all the multi-host rejoin test once failed 4 runs
// of 4 (session 5; it passed 2 of 2 so in session 7, cause not found). So
// for kWriterEventWindow after a writer event the loop also drains
// every kWriterEventPoll, and counts the drains that found samples no trigger
// announced (untriggered_drains()). Outside the window a safety drain every
// kSafetyDrain bounds how long any lost trigger could leave a sample unread.
void ReaderLoop::run() {
  using Clock = std::chrono::steady_clock;
  fdds::ConditionSeq active;
  // Samples that arrived before the thread started are drained first.
  drain_();
  Clock::time_point poll_until{};
  while (!stopping_) {
    const auto now = Clock::now();
    const bool polling = now < poll_until;
    if (polling) {
      const auto left = std::min<Clock::duration>(kWriterEventPoll, poll_until - now);
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      waitset_.wait(active, eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1000000000),
                                                           static_cast<uint32_t>(ns % 1000000000)));
    } else {
      waitset_.wait(active, eprosima::fastrtps::Duration_t(static_cast<int32_t>(kSafetyDrain.count() / 1000), 0));
    }
    if (stopping_) break;
    const bool triggered = std::find(active.begin(), active.end(), &reader_.get_statuscondition()) != active.end();
    const bool woken = std::find(active.begin(), active.end(), &wake_) != active.end();
    if (woken) {
      wake_.set_trigger_value(false);
      poll_until = Clock::now() + writer_event_window();
    }
    const bool nudged = std::find(active.begin(), active.end(), &nudge_) != active.end();
    if (nudged) nudge_.set_trigger_value(false);
    fdds::SampleInfo untaken;
    if (!triggered && !woken && !nudged &&
        reader_.get_first_untaken_info(&untaken) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      ++untriggered_drains_;
      // In the window after a writer event this is the known Fast DDS case; outside it, only the
      // safety drain found them, which was never seen: say so.
      spdlog::log(polling ? spdlog::level::debug : spdlog::level::warn,
                  "{}: unread samples without a data-available trigger ({} so far; found by the {})",
                  reader_.get_topicdescription()->get_name(), untriggered_drains_.load(),
                  polling ? "drains after a writer event" : "safety drain");
    }
    drain_();
  }
}

}  // namespace comuros::dds
