// Raw events from a foreign or broken participant: dropped before they are
// classified or shown in the chat when out of range (docs/reliability.md).
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "comuros/event_classifier/classifier.h"

namespace comuros::event_classifier {
namespace {

RawEvent fell() {
  RawEvent event;
  event.id("e1");
  event.source("burger");
  event.text("the green object fell");
  Observation o;
  o.object("green_object");
  o.relation("fell");
  o.support("floor");
  o.has_position(true);
  o.x(1.0);
  o.y(2.0);
  o.confidence(1.0);
  event.observations({o});
  return event;
}

TEST(RawEventCheck, AcceptsAnOrdinaryEvent) {
  Status checked = check_raw_event(fell());
  EXPECT_TRUE(checked) << checked.error().message;
}

TEST(RawEventCheck, DropsOversizedNonUtf8AndNonFiniteEventsNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::function<void(RawEvent&)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](RawEvent& e) { e.text(std::string(4001, 'x')); }, "event text is too long (4001 bytes, at most 4000)"},
      {[](RawEvent& e) { e.text("bad \xff byte"); }, "event text is not valid UTF-8"},
      {[](RawEvent& e) { e.source(std::string(300, 's')); }, "event source is too long"},
      {[](RawEvent& e) { e.id("\xc3"); }, "event id is not valid UTF-8"},
      {[nan](RawEvent& e) { e.stamp(nan); }, "event stamp is not finite"},
      {[nan](RawEvent& e) { e.observations()[0].x(nan); }, "position is not finite"},
      {[](RawEvent& e) { e.observations()[0].y(std::numeric_limits<double>::infinity()); }, "position is not finite"},
      {[](RawEvent& e) { e.observations()[0].confidence(-1.0); }, "confidence -1.000000 is outside 0..1"},
      {[](RawEvent& e) { e.observations()[0].object(std::string(1 << 20, 'o')); }, "observation object is too long"},
      {[](RawEvent& e) { e.observations(std::vector<Observation>(65, e.observations()[0])); }, "more than 64 observations"},
  };
  for (const Case& c : cases) {
    RawEvent event = fell();
    c.edit(event);
    Status checked = check_raw_event(event);
    ASSERT_FALSE(checked) << c.expected;
    EXPECT_NE(checked.error().message.find(c.expected), std::string::npos) << checked.error().message;
    EXPECT_LT(checked.error().message.size(), 200u) << "the value is never quoted back";
  }
}

}  // namespace
}  // namespace comuros::event_classifier
