#include "comuros/event_classifier/burst_filter.h"

#include <algorithm>
#include <cctype>

namespace comuros::event_classifier {

std::string BurstFilter::signature(const RawEvent& event) {
  std::string key;
  for (const Observation& observation : event.observations()) {
    key += observation.object() + "|" + observation.relation() + "|" + observation.support() + ";";
  }
  if (!key.empty()) return "obs:" + key;
  std::string normalised;
  bool space = false;
  for (char c : event.text()) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      if (space && !normalised.empty()) normalised += ' ';
      normalised += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      space = false;
    } else {
      space = true;
    }
  }
  return "text:" + normalised;
}

void BurstFilter::forget_expired(double now_s) {
  std::erase_if(last_seen_, [&](const auto& entry) { return now_s - entry.second >= options_.same_event_window_s; });
  for (auto source = by_source_.begin(); source != by_source_.end();) {
    auto& times = source->second;
    while (!times.empty() && now_s - times.front() >= options_.rate_window_s) times.pop_front();
    source = times.empty() ? by_source_.erase(source) : std::next(source);
  }
  // Amortised: the next clean-up when the live entries have doubled.
  next_cleanup_at_ = std::max<std::size_t>(256, 2 * tracked());
}

Verdict BurstFilter::admit(const RawEvent& event, double now_s) {
  if (tracked() >= next_cleanup_at_) forget_expired(now_s);
  const std::string key = signature(event);
  auto seen = last_seen_.find(key);
  if (seen != last_seen_.end() && now_s - seen->second < options_.same_event_window_s) {
    seen->second = now_s;  // a continuing burst stays one event
    return Verdict::kDuplicate;
  }
  auto& times = by_source_[event.source()];
  while (!times.empty() && now_s - times.front() >= options_.rate_window_s) times.pop_front();
  if (times.size() >= options_.max_per_source) return Verdict::kRateLimited;
  times.push_back(now_s);
  last_seen_[key] = now_s;
  return Verdict::kAccept;
}

}  // namespace comuros::event_classifier
