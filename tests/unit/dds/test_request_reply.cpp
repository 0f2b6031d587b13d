#include <gtest/gtest.h>

#include <atomic>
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
