// ReaderEvents decides from the absolute matched count whether a callback is
// a match or an unmatch: Fast DDS 2.9.1 passes its live status, and a thread
// reading the status at the same time (Reader::matched_writers(), which every
// waiting Requester polls) zeroes current_count_change first. Reading the
// change made a rematched writer stay "lost", and its samples were dropped as
// stale from then on (the multi-host rejoin failure, docs/multihost.md).
#include <gtest/gtest.h>

#include <vector>

#include "comuros/dds/reader_events.h"

namespace comuros {
namespace {

namespace fdds = eprosima::fastdds::dds;

eprosima::fastrtps::rtps::InstanceHandle_t writer_handle(uint8_t id) {
  eprosima::fastrtps::rtps::InstanceHandle_t handle;
  for (size_t i = 0; i < 16; ++i) handle.value[i] = static_cast<uint8_t>(i == 15 ? id : 0x10 + i);
  return handle;
}

fdds::SubscriptionMatchedStatus matched(int32_t count, int32_t change, uint8_t writer) {
  fdds::SubscriptionMatchedStatus status;
  status.current_count = count;
  status.current_count_change = change;
  status.last_publication_handle = writer_handle(writer);
  return status;
}

TEST(ReaderEvents, MatchUnmatchAndRematchAreReportedInOrder) {
  int wakes = 0;
  dds::ReaderEvents events("t", [&] { ++wakes; });
  events.on_subscription_matched(nullptr, matched(1, 1, 7));
  events.on_subscription_matched(nullptr, matched(0, -1, 7));
  events.on_subscription_matched(nullptr, matched(1, 1, 7));
  const auto seen = events.take_events();
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_TRUE(seen[0].alive);
  EXPECT_FALSE(seen[1].alive);
  EXPECT_TRUE(seen[2].alive);
  EXPECT_EQ(seen[2].writer, dds::handle_bytes(writer_handle(7)));
  EXPECT_LE(seen[1].at_unix_ns, seen[2].at_unix_ns);
  EXPECT_EQ(wakes, 3);
  EXPECT_TRUE(events.take_events().empty());
}

TEST(ReaderEvents, RematchWhoseChangeAnotherThreadAlreadyReadIsStillReportedBack) {
  dds::ReaderEvents events("t", [] {});
  events.on_subscription_matched(nullptr, matched(1, 1, 1));  // the replier's writer
  events.on_subscription_matched(nullptr, matched(2, 1, 2));  // another one
  events.on_subscription_matched(nullptr, matched(1, 0, 1));  // writer 1 unmatched, change already read
  events.on_subscription_matched(nullptr, matched(2, 0, 1));  // writer 1 matched again, change already read
  const auto seen = events.take_events();
  ASSERT_EQ(seen.size(), 4u);
  EXPECT_FALSE(seen[2].alive);
  EXPECT_EQ(seen[2].writer, dds::handle_bytes(writer_handle(1)));
  EXPECT_TRUE(seen[3].alive);
  EXPECT_EQ(seen[3].writer, dds::handle_bytes(writer_handle(1)));
}

// The race this guards against was seen under load: "steady" (a sample every
// 50 ms) reported 131 ms after its first sample, with a 1000 ms deadline.
TEST(ReaderEvents, ADeadlineMissWithinHalfAPeriodOfASampleIsFalseAndOneAfterAWholePeriodIsNot) {
  using std::chrono::milliseconds;
  constexpr int64_t kMs = 1000000;
  const int64_t heard = 5000 * kMs;
  EXPECT_TRUE(dds::deadline_miss_is_false(heard, heard + 131 * kMs, milliseconds(1000)));
  EXPECT_TRUE(dds::deadline_miss_is_false(heard, heard + 499 * kMs, milliseconds(1000)));
  EXPECT_FALSE(dds::deadline_miss_is_false(heard, heard + 500 * kMs, milliseconds(1000)));
  EXPECT_FALSE(dds::deadline_miss_is_false(heard, heard + 990 * kMs, milliseconds(1000)));  // the timer a little early
  EXPECT_FALSE(dds::deadline_miss_is_false(heard, heard + 3000 * kMs, milliseconds(1000)));  // the third repeat
  EXPECT_TRUE(dds::deadline_miss_is_false(heard, heard + 1400 * kMs, milliseconds(3000)));
}

}  // namespace
}  // namespace comuros
