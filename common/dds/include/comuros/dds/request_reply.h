// Request/reply over a pair of topics. Each request carries a RequestHeader
// (client id, request id, deadline); the reply echoes it. Requesters drop
// replies meant for other clients; repliers drop requests past their deadline.
//
// No request is lost when a replier restarts: while a call waits, the
// requester watches the set of matched repliers and re-sends the same request
// (same request id) whenever a new one appears (request topics are volatile,
// so a replier that started after the write never saw it), and, as a safety
// net for a restart too quick to be seen as one (an unmatch and a match
// between two looks), again after 1 s, 2 s, 4 s, ... (at most every 8 s)
// while no reply has come. A waiting call sleeps until something happens: a
// reply, a match or unmatch on either topic (the endpoints' listeners), the
// next re-send, the caller giving up (wake_waiters), or the timeout; it does
// not poll. Repliers
// de-duplicate by (client id, request id): a copy of a request still being
// handled is dropped, a copy of one already answered gets the same reply
// again. So delivery is at-least-once to every live replier and handling is
// at-most-once per replier.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "comuros/clock.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/writer.h"
#include "comuros/expected.h"
#include "comuros/ids.h"

namespace comuros::dds {

struct RequesterOptions {
  // Re-send outstanding requests when a new replier matches (see above).
  bool resend_on_new_replier = true;
  // Unanswered requests are also re-sent after this, then at doubling
  // intervals up to resend_max (0 = never).
  std::chrono::milliseconds resend_first{1000};
  std::chrono::milliseconds resend_max{8000};
};

template <typename Req, typename Rep>
class Requester {
 public:
  Requester(Participant& participant, const TopicDef<Req>& request_topic, const TopicDef<Rep>& reply_topic,
            std::string client_id, RequesterOptions options = {})
      : client_id_(std::move(client_id)),
        options_(options),
        writer_(participant, request_topic),
        // Replies to other clients are not even sent here (first_string_filter.h);
        // on_reply still checks, for writers that cannot filter.
        reader_(participant, reply_topic, [this](const Rep& reply) { on_reply(reply); }, {}, {},
                typename Reader<Rep>::FirstStringFilter{client_id_}) {
    writer_.observe_matches([this] { matches_changed(); });
    reader_.observe_matches([this] { matches_changed(); });
  }
  // No match callback may run once the members it uses are gone.
  ~Requester() {
    reader_.observe_matches({});
    writer_.observe_matches({});
  }
  Requester(const Requester&) = delete;
  Requester& operator=(const Requester&) = delete;

  const std::string& client_id() const { return client_id_; }

  // True once a replier is matched both ways (our request writer sees its
  // reader and our reply reader sees its writer).
  bool wait_for_service(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      // The counts are read without mutex_: Fast DDS calls matches_changed
      // holding its own locks, and it takes mutex_.
      const std::uint64_t seen = match_generation_.load();
      if (service_matched()) return true;
      std::unique_lock<std::mutex> lock(mutex_);
      if (!replied_.wait_until(lock, until, [&] { return match_generation_.load() != seen; })) return false;
      ++wakeups_;
    }
  }

  // True while a replier is matched both ways.
  bool service_matched() const { return writer_.matched_readers() > 0 && reader_.matched_writers() > 0; }

  // Wakes every waiting call to look at its give_up flag again: call it
  // after setting one.
  void wake_waiters() {
    { std::lock_guard<std::mutex> lock(mutex_); }
    replied_.notify_all();
  }

  // How often waiting calls woke up so far (for tests: a wait wakes for
  // events, not on a timer).
  std::uint64_t wakeups() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return wakeups_;
  }

  // Sends `request` (its header is filled in here) and waits for the reply.
  // Thread-safe: concurrent calls wait independently. `give_up`, when given
  // and set (then wake_waiters()), ends the wait early (kCancelled) and stops
  // any re-sending: a caller that has abandoned a request must not have it
  // re-sent to a replier that appears later.
  Expected<Rep> call(Req request, std::chrono::milliseconds timeout, const std::atomic<bool>* give_up = nullptr) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    const auto remaining = [&] {
      return std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
    };
    if (!wait_for_service(remaining())) {
      return make_error(ErrorCode::kUnavailable, "no replier on " + writer_.topic_name() + " within " +
                                                     std::to_string(timeout.count()) + " ms");
    }
    const std::string request_id = unique_id(client_id_);
    request.header().client_id(client_id_);
    request.header().request_id(request_id);
    request.header().deadline_unix_s(wall_now_s() + static_cast<double>(timeout.count()) / 1000.0);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_.emplace(request_id, std::nullopt);
    }
    MatchWatch watch{writer_.matched_readers(), reader_.matched_writers(), options_.resend_first};
    watch.next_resend = std::chrono::steady_clock::now() + watch.period;
    if (Status written = writer_.write(request); !written) {
      forget(request_id);
      return written.error();
    }
    std::unique_lock<std::mutex> lock(mutex_);
    const auto answered = [&] { return pending_.at(request_id).has_value(); };
    const auto abandoned = [&] { return give_up != nullptr && give_up->load(); };
    std::uint64_t seen = match_generation_.load();
    while (!answered() && !abandoned() && std::chrono::steady_clock::now() < until) {
      const bool resends = options_.resend_on_new_replier;
      const auto wake_at = resends && watch.period.count() > 0 ? std::min(until, watch.next_resend) : until;
      replied_.wait_until(lock, wake_at, [&] {
        return answered() || abandoned() || (resends && match_generation_.load() != seen);
      });
      ++wakeups_;
      if (abandoned()) break;
      if (answered() || !resends) continue;
      seen = match_generation_.load();
      lock.unlock();
      if (watch.changed(writer_.matched_readers(), reader_.matched_writers(), options_.resend_max)) {
        if (Status written = writer_.write(request); written) ++watch.resent;
      }
      lock.lock();
    }
    std::optional<Rep> reply = std::move(pending_.at(request_id));
    pending_.erase(request_id);
    if (!reply && abandoned()) {
      return make_error(ErrorCode::kCancelled, "request on " + writer_.topic_name() + " abandoned by the caller");
    }
    if (!reply) {
      std::string why;
      if (watch.lost_all && writer_.matched_readers() == 0) {
        why = " (the replier went away during the call and none came back)";
      } else if (watch.resent > 0) {
        why = " (re-sent " + std::to_string(watch.resent) + " time(s))";
      }
      return make_error(ErrorCode::kTimeout, "no reply on " + writer_.topic_name() + " within " +
                                                 std::to_string(timeout.count()) + " ms" + why);
    }
    return std::move(*reply);
  }

 private:
  // Tells when the request should be written again: a replier matched that
  // was not there when we last wrote, or the periodic re-send is due, and a
  // replier is matched both ways.
  struct MatchWatch {
    int readers;
    int writers;
    std::chrono::milliseconds period;
    std::chrono::steady_clock::time_point next_resend{};
    bool owed = false;      // a new replier appeared; re-send once matched both ways
    bool lost_all = false;  // at some point no replier was matched
    int resent = 0;

    bool changed(int now_readers, int now_writers, std::chrono::milliseconds max_period) {
      if (now_readers > readers || now_writers > writers) owed = true;
      if (now_readers == 0) lost_all = true;
      readers = now_readers;
      writers = now_writers;
      const auto now = std::chrono::steady_clock::now();
      if (period.count() > 0 && now >= next_resend) {
        owed = true;
        period = std::min(period * 2, max_period);
        next_resend = now + period;
      }
      if (!owed || readers == 0 || writers == 0) return false;
      owed = false;
      return true;
    }
  };

  void on_reply(const Rep& reply) {
    if (reply.header().client_id() != client_id_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    auto found = pending_.find(reply.header().request_id());
    if (found == pending_.end() || found->second.has_value()) return;  // late or duplicate
    found->second = reply;
    replied_.notify_all();
  }
  // From the endpoints' listeners, on Fast DDS threads holding Fast DDS's
  // locks: only counts and wakes (mutex_ is never held while calling Fast DDS).
  void matches_changed() {
    ++match_generation_;
    { std::lock_guard<std::mutex> lock(mutex_); }
    replied_.notify_all();
  }
  void forget(const std::string& request_id) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.erase(request_id);
  }

  std::string client_id_;
  RequesterOptions options_;
  Writer<Req> writer_;
  mutable std::mutex mutex_;
  std::condition_variable replied_;
  std::map<std::string, std::optional<Rep>> pending_;
  std::atomic<std::uint64_t> match_generation_{0};  // bumped on every match or unmatch of either endpoint
  std::uint64_t wakeups_ = 0;                       // under mutex_
  Reader<Rep> reader_;  // last: its thread may call on_reply as soon as it exists
};

template <typename Req, typename Rep>
class Replier {
 public:
  using Reply = std::function<void(Rep)>;
  // The handler may answer at once or later from any thread, exactly once.
  using Handler = std::function<void(const Req&, Reply)>;

  Replier(Participant& participant, const TopicDef<Req>& request_topic, const TopicDef<Rep>& reply_topic,
          Handler handler)
      : handler_(std::move(handler)),
        writer_(participant, reply_topic),
        reader_(participant, request_topic, [this](const Req& request) { on_request(request); }) {}

 private:
  // What this replier knows about one (client id, request id).
  struct Seen {
    double forget_at_unix_s;
    std::optional<Rep> reply;  // empty while the handler works on it
  };
  static constexpr double kKeepWithoutDeadlineS = 120.0;  // requests without a deadline
  static constexpr double kKeepAfterDeadlineS = 5.0;

  void on_request(const Req& request) {
    const double now = wall_now_s();
    const double deadline = request.header().deadline_unix_s();
    if (deadline > 0.0 && now > deadline) return;  // the caller has given up
    const std::string key = request.header().client_id() + '\x1f' + request.header().request_id();
    {
      std::lock_guard<std::mutex> lock(seen_mutex_);
      for (auto it = seen_.begin(); it != seen_.end();) {
        it = it->second.forget_at_unix_s < now ? seen_.erase(it) : std::next(it);
      }
      if (auto found = seen_.find(key); found != seen_.end()) {
        if (found->second.reply) write(*found->second.reply);  // our reply was lost on the way: again
        return;                                                // still working on it: drop the copy
      }
      seen_.emplace(key, Seen{deadline > 0.0 ? deadline + kKeepAfterDeadlineS : now + kKeepWithoutDeadlineS, {}});
    }
    auto header = request.header();
    handler_(request, [this, header, key](Rep reply) {
      reply.header(header);
      {
        std::lock_guard<std::mutex> lock(seen_mutex_);
        if (auto found = seen_.find(key); found != seen_.end()) found->second.reply = reply;
      }
      write(reply);
    });
  }
  void write(const Rep& reply) {
    std::lock_guard<std::mutex> lock(write_mutex_);
    (void)writer_.write(reply);
  }

  Handler handler_;
  std::mutex seen_mutex_;
  std::map<std::string, Seen> seen_;
  std::mutex write_mutex_;
  Writer<Rep> writer_;
  Reader<Req> reader_;
};

}  // namespace comuros::dds
