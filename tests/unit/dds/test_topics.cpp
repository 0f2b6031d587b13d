// The per-robot driver topics: their names, their QoS, what a robot name may
// be, and that two robots' drivers do not hear each other.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "comuros/dds/driver_topic_readers.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/errors.h"
#include "comuros/testing/isolation.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;

TEST(DriverTopics, AreNamedForTheirRobotWithTheInterfaceQos) {
  const topics::DriverTopics link = topics::driver_topics("bot_007");
  EXPECT_EQ(link.goal.name, "comuros/driver/bot_007/goal");
  EXPECT_EQ(link.feedback.name, "comuros/driver/bot_007/feedback");
  EXPECT_EQ(link.result.name, "comuros/driver/bot_007/result");
  EXPECT_EQ(link.cancel.name, "comuros/driver/bot_007/cancel");
  EXPECT_EQ(link.state.name, "comuros/driver/bot_007/state");
  EXPECT_EQ(link.agent.name, "comuros/driver/bot_007/agent");
  EXPECT_EQ(link.state.qos.deadline, topics::kDriverStateDeadline);
  EXPECT_EQ(link.agent.qos.deadline, topics::kRobotStateDeadline);
  EXPECT_EQ(link.goal.qos.deadline, std::chrono::milliseconds::zero());
}

TEST(DriverTopics, ARobotNameThatCannotNameATopicIsAConfigErrorSayingWhatIsAllowed) {
  for (const char* bad : {"", "my robot", "a/b", "dog*", "x.y"}) {
    try {
      (void)topics::driver_topics(bad);
      ADD_FAILURE() << "'" << bad << "' accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("letters, digits, '_' and '-'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("'" + std::string(bad) + "'"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW((void)topics::driver_topics("Robot-Dog_2"));
}

TEST(DriverTopics, TheRobotIsReadBackFromATopicName) {
  EXPECT_EQ(topics::driver_topic_robot("comuros/driver/waffle/goal"), "waffle");
  EXPECT_EQ(topics::driver_topic_robot("comuros/driver/bot_100/agent"), "bot_100");
  EXPECT_EQ(topics::driver_topic_robot("comuros/driver/waffle/other"), "");
  EXPECT_EQ(topics::driver_topic_robot("comuros/driver/goal"), "");
  EXPECT_EQ(topics::driver_topic_robot("comuros/driver/a b/goal"), "");
  EXPECT_EQ(topics::driver_topic_robot("comuros/robot_state"), "");
}

// The point of per-robot topics: a robot's agent side matches its own
// driver only, however many robots share the domain; a tool can still watch
// several robots at once.
TEST(DriverTopics, OneRobotsTopicsMatchOnlyThatRobotsPeers) {
  const auto isolation = testing::make_isolation();
  dds::Participant waffle_driver(testing::participant_options(isolation, "waffle-driver"));
  dds::Participant burger_driver(testing::participant_options(isolation, "burger-driver"));
  dds::Participant waffle_agent(testing::participant_options(isolation, "waffle-agent"));
  dds::Writer<DriverState> waffle_state(waffle_driver, topics::driver_topics("waffle").state);
  dds::Writer<DriverState> burger_state(burger_driver, topics::driver_topics("burger").state);
  std::atomic<int> foreign{0}, own{0};
  dds::Reader<DriverState> states(waffle_agent, topics::driver_topics("waffle").state, [&](const DriverState& s) {
    ++(s.robot() == "waffle" ? own : foreign);
  });
  dds::DriverTopicReaders<DriverState> both(waffle_agent, {"waffle", "burger"}, &topics::DriverTopics::state,
                                            [](const DriverState&) {});
  ASSERT_TRUE(waffle_state.wait_for_readers(2, 10s));  // the agent's reader and the tool's
  ASSERT_TRUE(burger_state.wait_for_readers(1, 10s));  // the tool's only
  ASSERT_TRUE(testing::eventually([&] { return both.matched_writers() == 2; }, 10s));
  DriverState state;
  state.robot("burger");
  ASSERT_TRUE(burger_state.write(state));
  state.robot("waffle");
  ASSERT_TRUE(waffle_state.write(state));
  ASSERT_TRUE(testing::eventually([&] { return own.load() == 1; }, 10s));
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(foreign.load(), 0);
  EXPECT_EQ(states.matched_writers(), 1);
  EXPECT_EQ(burger_state.matched_readers(), 1);
}

}  // namespace
}  // namespace comuros
