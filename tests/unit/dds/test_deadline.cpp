// The Deadline QoS of the facade: writers of a topic with a deadline offer it,
// a Reader that asks is told which instance fell silent (and again each period
// while it stays silent), and a deadline no writer could meet is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/errors.h"
#include "comuros/testing/isolation.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
using testing::eventually;

const dds::TopicDef<RobotState> kWatched{"test/deadline/robot_state", dds::QosOptions::state().with_deadline(500ms)};

class MissLog {
 public:
  void add(const std::string& robot) {
    std::lock_guard<std::mutex> lock(mutex_);
    misses_.push_back(robot);
  }
  long count(const std::string& robot) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::count(misses_.begin(), misses_.end(), robot);
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> misses_;
};

RobotState state_of(const std::string& robot) {
  RobotState state;
  state.robot(robot);
  state.mode("idle");
  return state;
}

TEST(Deadline, TheSilentInstanceIsReportedEveryPeriodAndTheSteadyOneNever) {
  const auto isolation = testing::make_isolation();
  dds::Participant writer_side(testing::participant_options(isolation, "deadline-writer"));
  dds::Participant reader_side(testing::participant_options(isolation, "deadline-reader"));
  MissLog misses;
  std::atomic<int> samples{0};
  dds::Reader<RobotState> reader(
      reader_side, kWatched, [&](const RobotState&) { ++samples; }, {},
      dds::Reader<RobotState>::Deadline{1000ms, [&](const RobotState& key) { misses.add(key.robot()); }});
  dds::Writer<RobotState> writer(writer_side, kWatched);
  ASSERT_TRUE(writer.wait_for_readers(1, 10s));

  std::atomic<bool> stopping{false};
  std::thread steady([&] {  // "steady" writes 20 times a period
    while (!stopping) {
      (void)writer.write(state_of("steady"));
      std::this_thread::sleep_for(50ms);
    }
  });
  ASSERT_TRUE(writer.write(state_of("quiet")));  // once, then silence
  const bool repeated = eventually([&] { return misses.count("quiet") >= 2; }, 15s);
  const long steady_misses = misses.count("steady");
  ASSERT_TRUE(writer.write(state_of("quiet")));  // back: delivered as any sample
  const int before = samples.load();
  const bool delivered = eventually([&] { return samples.load() > before; }, 5s);
  stopping = true;
  steady.join();
  EXPECT_TRUE(repeated) << "quiet missed its deadline " << misses.count("quiet") << " times";
  EXPECT_EQ(steady_misses, 0);
  EXPECT_TRUE(delivered);
}

TEST(Deadline, AReaderAskingForLessThanTheWritersOfferIsRefusedWithTheFix) {
  const auto isolation = testing::make_isolation();
  dds::Participant participant(testing::participant_options(isolation, "deadline-refused"));
  try {
    dds::Reader<RobotState> reader(participant, kWatched, [](const RobotState&) {}, {},
                                   dds::Reader<RobotState>::Deadline{200ms, [](const RobotState&) {}});
    FAIL() << "a 200 ms deadline on a topic whose writers offer 500 ms was accepted";
  } catch (const DdsError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("test/deadline/robot_state"), std::string::npos) << message;
    EXPECT_NE(message.find("at least 500 ms"), std::string::npos) << message;
  }
  try {
    dds::Reader<ChatMessage> reader(participant, topics::kChat, [](const ChatMessage&) {}, {},
                                    dds::Reader<ChatMessage>::Deadline{1000ms, [](const ChatMessage&) {}});
    FAIL() << "a deadline on a topic without one was accepted";
  } catch (const DdsError& error) {
    EXPECT_NE(std::string(error.what()).find("has no deadline"), std::string::npos) << error.what();
  }
}

// Why a writer outside the facade must offer the deadline: one that offers
// none (the default) is never matched by a reader that asks for one, while a
// reader that asks for none matches it.
TEST(Deadline, AWriterOfferingNoDeadlineDoesNotMatchAReaderThatAsksForOne) {
  const auto isolation = testing::make_isolation();
  dds::Participant participant(testing::participant_options(isolation, "deadline-rxo"));
  const dds::TopicDef<RobotState> unpromised{kWatched.name, dds::QosOptions::state()};
  dds::Writer<RobotState> writer(participant, unpromised);
  dds::Reader<RobotState> asking(participant, kWatched, [](const RobotState&) {}, {},
                                 dds::Reader<RobotState>::Deadline{0ms, [](const RobotState&) {}});
  EXPECT_FALSE(writer.wait_for_readers(1, 1500ms));
  dds::Reader<RobotState> plain(participant, kWatched, [](const RobotState&) {});
  EXPECT_TRUE(writer.wait_for_readers(1, 10s));
  EXPECT_EQ(writer.matched_readers(), 1);
}

}  // namespace
}  // namespace comuros
