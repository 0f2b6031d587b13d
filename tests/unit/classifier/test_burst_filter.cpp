#include <gtest/gtest.h>

#include "comuros/event_classifier/burst_filter.h"

namespace comuros::event_classifier {
namespace {

RawEvent fall(const std::string& source, double x) {
  RawEvent event;
  event.id(source + std::to_string(x));
  event.source(source);
  event.text("green_object fell at (" + std::to_string(x) + ", 0)");
  Observation observation;
  observation.object("green_object");
  observation.relation("fell");
  observation.support("floor");
  observation.has_position(true);
  observation.x(x);
  event.observations({observation});
  return event;
}

RawEvent said(const std::string& source, const std::string& text) {
  RawEvent event;
  event.source(source);
  event.text(text);
  return event;
}

TEST(BurstFilter, TheSameFallSeenByTwoRobotsOrInTenFramesIsOneEvent) {
  BurstFilter filter;
  EXPECT_EQ(filter.admit(fall("burger", 1.50), 0.0), Verdict::kAccept);
  EXPECT_EQ(filter.admit(fall("waffle", 1.52), 0.2), Verdict::kDuplicate);
  for (int frame = 0; frame < 10; ++frame) {
    EXPECT_EQ(filter.admit(fall("burger", 1.5 + 0.001 * frame), 0.3 + 0.1 * frame), Verdict::kDuplicate);
  }
}

TEST(BurstFilter, TheSameThingLaterIsANewEvent) {
  BurstFilter filter({2.0, 5, 10.0});
  EXPECT_EQ(filter.admit(fall("burger", 1.5), 0.0), Verdict::kAccept);
  EXPECT_EQ(filter.admit(fall("burger", 1.5), 5.0), Verdict::kAccept);
}

TEST(BurstFilter, TextEventsCompareNormalised) {
  BurstFilter filter;
  EXPECT_EQ(filter.admit(said("user", "It stopped raining."), 0.0), Verdict::kAccept);
  EXPECT_EQ(filter.admit(said("cctv", "it  stopped RAINING"), 1.0), Verdict::kDuplicate);
  EXPECT_EQ(filter.admit(said("cctv", "it started raining"), 1.0), Verdict::kAccept);
}

TEST(BurstFilter, AFloodingSourceIsRateLimitedOthersAreNot) {
  BurstFilter filter({10.0, 3, 10.0});
  for (int i = 0; i < 3; ++i) EXPECT_EQ(filter.admit(said("spammer", "event " + std::to_string(i)), i), Verdict::kAccept);
  EXPECT_EQ(filter.admit(said("spammer", "event 99"), 3.0), Verdict::kRateLimited);
  EXPECT_EQ(filter.admit(said("burger", "a box fell"), 3.0), Verdict::kAccept);
  EXPECT_EQ(filter.admit(said("spammer", "event 100"), 20.0), Verdict::kAccept);
}

TEST(BurstFilter, AFloodOfDistinctTextsAndSourcesDoesNotGrowItsMemory) {
  BurstFilter filter;  // windows of 10 s
  std::size_t most = 0;
  for (int i = 0; i < 20000; ++i) {  // 100 new events a second, each text and source new
    const double now = 0.01 * i;
    EXPECT_EQ(filter.admit(said("source-" + std::to_string(i), "event number " + std::to_string(i)), now), Verdict::kAccept);
    most = std::max(most, filter.tracked());
  }
  // Inside the windows: 10 s x 100 events x (a signature + a source); at most twice that before a clean-up.
  EXPECT_LE(most, 4u * 1000u + 256u) << "expired signatures and sources are dropped";
  EXPECT_EQ(filter.admit(said("source-19999", "event number 19999"), 200.0), Verdict::kDuplicate)
      << "what is still inside its window is kept";
}

}  // namespace
}  // namespace comuros::event_classifier
