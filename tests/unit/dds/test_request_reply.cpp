#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include <fastdds/dds/publisher/qos/PublisherQos.hpp>

#include "comuros/dds/request_reply.h"
#include "comuros/dds/topics.h"
#include "comuros/testing/isolation.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
using LlmRequester = dds::Requester<LlmRequest, LlmReply>;
using LlmReplier = dds::Replier<LlmRequest, LlmReply>;
using testing::eventually;

TEST(RequestReply, EachClientGetsOnlyItsOwnReplies) {
  const auto isolation = testing::make_isolation();
  dds::Participant server_side(testing::participant_options(isolation, "server"));
  LlmReplier replier(server_side, topics::kLlmRequest, topics::kLlmReply, [](const LlmRequest& request, auto reply) {
    LlmReply answer;
    answer.ok(true);
    answer.content("echo:" + request.route());
    reply(answer);
  });
  dds::Participant client_side(testing::participant_options(isolation, "clients"));
  LlmRequester first(client_side, topics::kLlmRequest, topics::kLlmReply, "first");
  LlmRequester second(client_side, topics::kLlmRequest, topics::kLlmReply, "second");
  std::vector<std::thread> threads;
  std::atomic<int> good{0};
  for (int i = 0; i < 8; ++i) {
    threads.emplace_back([&, i] {
      LlmRequester& client = (i % 2 == 0) ? first : second;
      LlmRequest request;
      request.route("r" + std::to_string(i));
      auto reply = client.call(request, 5s);
      if (reply && reply->content() == "echo:r" + std::to_string(i) &&
          reply->header().client_id() == client.client_id()) {
        ++good;
      }
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(good.load(), 8);
}

TEST(RequestReply, NoReplierIsUnavailableWithinTheTimeout) {
  const auto isolation = testing::make_isolation();
  dds::Participant client_side(testing::participant_options(isolation, "lonely"));
  LlmRequester client(client_side, topics::kLlmRequest, topics::kLlmReply, "lonely");
  const auto start = std::chrono::steady_clock::now();
  auto reply = client.call(LlmRequest{}, 300ms);
  ASSERT_FALSE(reply);
  EXPECT_EQ(reply.error().code, ErrorCode::kUnavailable);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);
}

TEST(RequestReply, SilentReplierTimesOut) {
  const auto isolation = testing::make_isolation();
  dds::Participant server_side(testing::participant_options(isolation, "mute"));
  LlmReplier replier(server_side, topics::kLlmRequest, topics::kLlmReply, [](const LlmRequest&, auto) {});
  dds::Participant client_side(testing::participant_options(isolation, "asker"));
  LlmRequester client(client_side, topics::kLlmRequest, topics::kLlmReply, "asker");
  auto reply = client.call(LlmRequest{}, 500ms);
  ASSERT_FALSE(reply);
  EXPECT_EQ(reply.error().code, ErrorCode::kTimeout);
}

// A call waits for its reply asleep: it wakes for the reply, a match or
// unmatch, and its safety re-send (after 1 s), not every few milliseconds.
// A driver's goal stays outstanding for the whole drive, so a polling wait
// cost every moving robot tens of wake-ups a second.
TEST(RequestReply, AWaitingCallSleepsUntilSomethingHappens) {
  const auto isolation = testing::make_isolation();
  dds::Participant server_side(testing::participant_options(isolation, "slow"));
  std::mutex mutex;
  std::vector<LlmReplier::Reply> held;
  LlmReplier replier(server_side, topics::kLlmRequest, topics::kLlmReply, [&](const LlmRequest&, LlmReplier::Reply reply) {
    std::lock_guard<std::mutex> lock(mutex);
    held.push_back(std::move(reply));  // answered later, from the test's thread
  });
  dds::Participant client_side(testing::participant_options(isolation, "patient"));
  LlmRequester client(client_side, topics::kLlmRequest, topics::kLlmReply, "patient");
  ASSERT_TRUE(client.wait_for_service(5s));
  const std::uint64_t before = client.wakeups();
  Expected<LlmReply> result = make_error(ErrorCode::kInternal, "not called");
  std::thread caller([&] { result = client.call(LlmRequest{}, 10s); });
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return !held.empty();
  }, 5000ms));
  std::this_thread::sleep_for(1500ms);  // the reply takes its time; the call waits meanwhile
  {
    std::lock_guard<std::mutex> lock(mutex);
    LlmReply answer;
    answer.ok(true);
    answer.content("late");
    held.front()(answer);
  }
  caller.join();
  ASSERT_TRUE(result) << result.error().message;
  EXPECT_EQ(result->content(), "late");
  // The re-send after 1 s, the reply, perhaps a copy's repeated reply: a few,
  // where a 25 ms poll woke 60 times.
  EXPECT_LE(client.wakeups() - before, 5u);
}

// A caller that gives up is woken at once, not at the call's timeout (no
// periodic re-send here either, which would wake it after 1 s).
TEST(RequestReply, AGivenUpCallReturnsWhenWoken) {
  const auto isolation = testing::make_isolation();
  dds::Participant server_side(testing::participant_options(isolation, "mute"));
  LlmReplier replier(server_side, topics::kLlmRequest, topics::kLlmReply, [](const LlmRequest&, auto) {});
  dds::Participant client_side(testing::participant_options(isolation, "quitter"));
  dds::RequesterOptions options;
  options.resend_first = std::chrono::milliseconds(0);
  LlmRequester client(client_side, topics::kLlmRequest, topics::kLlmReply, "quitter", options);
  ASSERT_TRUE(client.wait_for_service(5s));
  std::atomic<bool> give_up{false};
  std::atomic<bool> returned{false};
  Expected<LlmReply> result = make_error(ErrorCode::kInternal, "not called");
  std::thread caller([&] {
    result = client.call(LlmRequest{}, 60s, &give_up);
    returned = true;
  });
  std::this_thread::sleep_for(200ms);
  EXPECT_FALSE(returned.load());
  give_up = true;
  client.wake_waiters();
  EXPECT_TRUE(eventually([&] { return returned.load(); }, 5000ms)) << "still waiting after being woken";
  caller.join();
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().code, ErrorCode::kCancelled);
}

// Moves the participant's publisher (its writers) to another partition:
// every remote reader unmatches those writers, and matches the same writers
// (same GUIDs) again when they move back, as after a link cut and rejoin.
void move_writers(dds::Participant& participant, const std::string& partition) {
  eprosima::fastdds::dds::PublisherQos qos = participant.publisher().get_qos();
  qos.partition().clear();
  qos.partition().push_back(partition.c_str());
  ASSERT_EQ(participant.publisher().set_qos(qos), ReturnCode_t::RETCODE_OK);
}

// The driver's case after a rejoin: its requester's reply reader had lost
// the world's reply writer, other calls were polling the matched status all
// the while, and the same writer is matched again. Replies must be taken
// again (they were dropped as "stale samples of a lost writer" for good when
// the rematch went unnoticed).
TEST(RequestReply, RepliesArriveAgainWhenTheSameReplierIsMatchedAgain) {
  const auto isolation = testing::make_isolation();
  dds::Participant server_side(testing::participant_options(isolation, "world"));
  LlmReplier replier(server_side, topics::kLlmRequest, topics::kLlmReply, [](const LlmRequest& request, auto reply) {
    LlmReply answer;
    answer.ok(true);
    answer.content("echo:" + request.route());
    reply(answer);
  });
  dds::Participant client_side(testing::participant_options(isolation, "driver"));
  LlmRequester client(client_side, topics::kLlmRequest, topics::kLlmReply, "driver");
  LlmRequest request;
  request.route("ping");
  ASSERT_TRUE(client.call(request, 5s));

  // Callers that keep waiting for the service, as a driver does while cut off.
  std::atomic<bool> stop{false};
  std::vector<std::thread> pollers;
  for (int i = 0; i < 2; ++i) {
    pollers.emplace_back([&] {
      while (!stop) (void)client.call(request, 50ms);
    });
  }
  // And one that reads the matched status without pause, so the listener's
  // own read races with it as often as possible.
  pollers.emplace_back([&] {
    while (!stop) (void)client.wait_for_service(0ms);
  });
  int answered_after_rematch = 0;
  constexpr int kRounds = 10;
  for (int round = 0; round < kRounds; ++round) {
    move_writers(server_side, isolation.partition + "-away");
    EXPECT_TRUE(eventually([&] { return !client.wait_for_service(0ms); }, 5000ms)) << "round " << round;
    move_writers(server_side, isolation.partition);
    auto reply = client.call(request, 5s);
    if (reply && reply->content() == "echo:ping") {
      ++answered_after_rematch;
    } else {
      ADD_FAILURE() << "round " << round << ": " << (reply ? reply->content() : reply.error().message);
    }
  }
  stop = true;
  for (auto& poller : pollers) poller.join();
  EXPECT_EQ(answered_after_rematch, kRounds);
}

}  // namespace
}  // namespace comuros
