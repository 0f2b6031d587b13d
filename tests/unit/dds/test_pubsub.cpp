#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <vector>

#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/testing/isolation.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
using testing::eventually;

TEST(PubSub, DeliversEverySampleInOrder) {
  const auto isolation = testing::make_isolation();
  dds::Participant participant(testing::participant_options(isolation, "pubsub"));
  std::mutex mutex;
  std::vector<std::string> received;
  dds::Reader<ChatMessage> reader(participant, topics::kChat, [&](const ChatMessage& message) {
    std::lock_guard<std::mutex> lock(mutex);
    received.push_back(message.text());
  });
  dds::Writer<ChatMessage> writer(participant, topics::kChat);
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  for (int i = 0; i < 200; ++i) {
    ChatMessage message;
    message.id("m" + std::to_string(i));
    message.text("hello " + std::to_string(i));
    ASSERT_TRUE(writer.write(message));
  }
  ASSERT_TRUE(eventually([&] { std::lock_guard<std::mutex> l(mutex); return received.size() == 200; }, 10s));
  for (int i = 0; i < 200; ++i) EXPECT_EQ(received[static_cast<size_t>(i)], "hello " + std::to_string(i));
}

TEST(PubSub, LateJoinerGetsStateOfEveryInstanceBeyondTheDefaultLimitOfTen) {
  const auto isolation = testing::make_isolation();
  dds::Participant publisher_side(testing::participant_options(isolation, "state-writer"));
  dds::Writer<RobotState> writer(publisher_side, topics::kRobotState);
  for (int i = 0; i < 50; ++i) {
    RobotState state;
    state.robot("robot_" + std::to_string(i));
    state.mode("idle");
    ASSERT_TRUE(writer.write(state)) << "instance " << i;
  }
  dds::Participant late(testing::participant_options(isolation, "late-reader"));
  std::mutex mutex;
  std::set<std::string> robots;
  dds::Reader<RobotState> reader(late, topics::kRobotState, [&](const RobotState& state) {
    std::lock_guard<std::mutex> lock(mutex);
    robots.insert(state.robot());
  });
  EXPECT_TRUE(eventually([&] { std::lock_guard<std::mutex> l(mutex); return robots.size() == 50; }, 10s));
}

// Task ids keep growing. Keyed by task, a robot's status writer refused its
// 2001st task (Fast DDS's instance limit, qos.cpp) and readers dropped new
// instances; keyed by robot, every status is delivered however many tasks
// there are, and a late joiner gets each robot's recent ones.
TEST(PubSub, TaskStatusesOfThousandsOfTasksAreAllDeliveredAndALateJoinerGetsTheRecentOnes) {
  const auto isolation = testing::make_isolation();
  dds::Participant participant(testing::participant_options(isolation, "statuses"));
  std::mutex mutex;
  std::set<std::string> received;
  dds::Reader<TaskStatus> reader(participant, topics::kTaskStatus, [&](const TaskStatus& status) {
    std::lock_guard<std::mutex> lock(mutex);
    received.insert(status.robot() + "/" + status.task_id());
  });
  dds::Writer<TaskStatus> writer(participant, topics::kTaskStatus);
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  constexpr int kTasks = 2300;
  for (int i = 0; i < kTasks; ++i) {
    for (const char* robot : {"waffle", "burger"}) {
      TaskStatus status;
      status.task_id("t" + std::to_string(i));
      status.robot(robot);
      status.state(TASK_COMPLETED);
      ASSERT_TRUE(writer.write(status)) << robot << " task " << i;
    }
    if (i % 20 == 19) {  // at a robot's pace: a reader keeps the last 64 per robot it has not taken yet
      const std::size_t sent = 2 * static_cast<std::size_t>(i + 1);
      ASSERT_TRUE(eventually([&] { std::lock_guard<std::mutex> l(mutex); return received.size() == sent; }, 10s))
          << "task " << i << ": received " << received.size() << " of " << sent;
    }
  }
  EXPECT_TRUE(eventually([&] { std::lock_guard<std::mutex> l(mutex); return received.size() == 2 * kTasks; }, 20s))
      << "received " << received.size() << " of " << 2 * kTasks;
  dds::Participant late(testing::participant_options(isolation, "late-statuses"));
  std::set<std::string> recent;
  dds::Reader<TaskStatus> late_reader(late, topics::kTaskStatus, [&](const TaskStatus& status) {
    std::lock_guard<std::mutex> lock(mutex);
    recent.insert(status.robot() + "/" + status.task_id());
  });
  EXPECT_TRUE(eventually([&] { std::lock_guard<std::mutex> l(mutex); return recent.size() == 2 * 64; }, 10s))
      << "got " << recent.size();
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(recent.count("waffle/t" + std::to_string(kTasks - 1)), 1u);
  EXPECT_EQ(recent.count("burger/t" + std::to_string(kTasks - 64)), 1u);
  EXPECT_EQ(recent.count("burger/t" + std::to_string(kTasks - 65)), 0u);
}

TEST(PubSub, PartitionsIsolate) {
  auto isolation = testing::make_isolation();
  dds::Participant a(testing::participant_options(isolation, "a"));
  isolation.partition += "-other";
  dds::Participant b(testing::participant_options(isolation, "b"));
  std::atomic<int> count{0};
  dds::Reader<ChatMessage> reader(b, topics::kChat, [&](const ChatMessage&) { ++count; });
  dds::Writer<ChatMessage> writer(a, topics::kChat);
  EXPECT_FALSE(writer.wait_for_readers(1, 500ms));
  ChatMessage message;
  ASSERT_TRUE(writer.write(message));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(count.load(), 0);
}

TEST(PubSub, LargeSamplesArriveWhole) {
  const auto isolation = testing::make_isolation();
  dds::Participant participant(testing::participant_options(isolation, "large"));
  std::mutex mutex;
  std::string got;
  dds::Reader<LlmRequest> reader(participant, topics::kLlmRequest, [&](const LlmRequest& request) {
    std::lock_guard<std::mutex> lock(mutex);
    got = request.context_json();
  });
  dds::Writer<LlmRequest> writer(participant, topics::kLlmRequest);
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  LlmRequest request;
  std::string big(300000, 'x');
  big.back() = 'y';
  request.context_json(big);
  ASSERT_TRUE(writer.write(request));
  ASSERT_TRUE(eventually([&] { std::lock_guard<std::mutex> l(mutex); return !got.empty(); }, 10s));
  EXPECT_EQ(got, big);
}

}  // namespace
}  // namespace comuros
