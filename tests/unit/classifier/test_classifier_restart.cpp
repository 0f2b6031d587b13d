// A restarted event classifier gets the raw events still in their writers'
// history and classifies them again; the chat must show each event's
// classification once, so both runs' chat lines carry the same message id,
// and the task manager still gets the decision (it drops repeats by event id).
#include <gtest/gtest.h>

#include <memory>
#include <mutex>
#include <vector>

#include "comuros/dds/reader.h"
#include "comuros/dds/request_reply.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/event_classifier/classifier.h"
#include "comuros/scenario/scenario.h"
#include "comuros/testing/isolation.h"

namespace comuros::event_classifier {
namespace {

using namespace std::chrono_literals;
using comuros::testing::eventually;

template <typename T>
class Collected {
 public:
  void add(const T& sample) {
    std::lock_guard<std::mutex> lock(mutex_);
    samples_.push_back(sample);
  }
  std::vector<T> all() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<T> samples_;
};

TEST(ClassifierRestart, ReClassifiedEventsKeepTheirChatIdAndReachTheTaskManagerAgain) {
  const auto isolation = comuros::testing::make_isolation();
  auto loaded = scenario::load(std::string(COMUROS_SOURCE_DIR) + "/scenarios/hardware_experiment");
  ASSERT_TRUE(loaded) << loaded.error().message;

  // The rest of the system: a fake gateway, burger's event writer, a chat and a task-manager reader.
  dds::Participant system(comuros::testing::participant_options(isolation, "system"));
  dds::Replier<LlmRequest, LlmReply> gateway(system, topics::kLlmRequest, topics::kLlmReply,
                                             [](const LlmRequest&, auto reply) {
                                               LlmReply answer;
                                               answer.ok(true);
                                               answer.content(R"({"relevant": true, "reason": "the carried object fell"})");
                                               reply(answer);
                                             });
  Collected<ChatMessage> chat;
  Collected<ClassifiedEvent> classified;
  dds::Reader<ChatMessage> chat_reader(system, topics::kChat, [&](const ChatMessage& m) { chat.add(m); });
  dds::Reader<ClassifiedEvent> classified_reader(system, topics::kClassifiedEvent,
                                                 [&](const ClassifiedEvent& e) { classified.add(e); });
  dds::Writer<RawEvent> events(system, topics::kRawEvent);
  dds::Writer<Plan> plans(system, topics::kPlan);
  Plan plan;
  plan.plan_id("p1");
  plan.revision(1);
  ASSERT_TRUE(plans.write(plan));

  RawEvent fall;
  fall.id("burger-fall-1");
  fall.source("burger");
  fall.text("the green object fell off robot_dog");
  fall.stamp(1.0);

  {
    dds::Participant first(comuros::testing::participant_options(isolation, "classifier"));
    EventClassifier classifier(first, *loaded, {}, 2000ms);
    ASSERT_TRUE(events.write(fall));
    ASSERT_TRUE(eventually([&] { return classified.all().size() == 1 && chat.all().size() == 1; }, 15s));
  }  // killed: its writers and their history are gone

  dds::Participant second(comuros::testing::participant_options(isolation, "classifier-again"));
  EventClassifier restarted(second, *loaded, {}, 2000ms);
  ASSERT_TRUE(eventually([&] { return classified.all().size() == 2 && chat.all().size() == 2; }, 15s))
      << "the restarted classifier did not re-classify the event from burger's history";

  const auto lines = chat.all();
  EXPECT_EQ(lines[0].id(), lines[1].id()) << "a chat reader dropping repeats by id would show it twice";
  EXPECT_EQ(lines[0].ref(), "burger-fall-1");
  EXPECT_EQ(lines[0].role(), CHAT_EVENT);
  const auto decisions = classified.all();
  EXPECT_EQ(decisions[0].id(), decisions[1].id());
  EXPECT_TRUE(decisions[1].relevant());
}

TEST(ClassifierRestart, DifferentEventsGetDifferentChatIds) {
  RawEvent a;
  a.id("e1");
  a.source("burger");
  RawEvent b = a;
  b.id("e2");
  RawEvent c = a;
  c.source("waffle");
  EXPECT_NE(event_chat_id(a), event_chat_id(b));
  EXPECT_NE(event_chat_id(a), event_chat_id(c));
  EXPECT_EQ(event_chat_id(a), event_chat_id(RawEvent(a)));
}

}  // namespace
}  // namespace comuros::event_classifier
