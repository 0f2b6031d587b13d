// Bursts of the same event (one fall seen by two robots, or in ten frames)
// become one event; a source that floods is rate-limited.
#pragma once

#include <deque>
#include <map>
#include <string>
#include <vector>

#include <comuros_idl/Event.h>

namespace comuros::event_classifier {

struct BurstFilterOptions {
  double same_event_window_s = 10.0;  // identical events within this window are one
  size_t max_per_source = 5;          // at most this many events ...
  double rate_window_s = 10.0;        // ... per source in this window
};

enum class Verdict { kAccept, kDuplicate, kRateLimited };

class BurstFilter {
 public:
  explicit BurstFilter(BurstFilterOptions options = {}) : options_(options) {}
  // `now_s` is any monotonic clock in seconds.
  Verdict admit(const RawEvent& event, double now_s);

  // What makes two events "the same": their observations (object, relation,
  // support) if any, else their normalised text.
  static std::string signature(const RawEvent& event);

  // Signatures and sources it keeps times for: only those inside their windows
  // (plus at most what arrived since the last clean-up), however long it runs
  // and however many distinct texts or source names a flood brings.
  std::size_t tracked() const { return last_seen_.size() + by_source_.size(); }

 private:
  void forget_expired(double now_s);

  BurstFilterOptions options_;
  std::size_t next_cleanup_at_ = 256;  // tracked() at which expired entries are dropped
  std::map<std::string, double> last_seen_;             // signature -> time
  std::map<std::string, std::deque<double>> by_source_;  // source -> recent times
};

}  // namespace comuros::event_classifier
