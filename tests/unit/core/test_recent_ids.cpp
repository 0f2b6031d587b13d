#include <gtest/gtest.h>

#include <string>

#include "comuros/recent_ids.h"

namespace comuros {
namespace {

TEST(RecentIds, DropsRepeatsAndForgetsTheOldestBeyondItsCapacity) {
  RecentIds ids(3);
  EXPECT_TRUE(ids.insert("a"));
  EXPECT_FALSE(ids.insert("a"));
  EXPECT_TRUE(ids.insert("b"));
  EXPECT_TRUE(ids.insert("c"));
  EXPECT_FALSE(ids.insert("a"));  // a repeat does not refresh nor push anything out
  EXPECT_TRUE(ids.insert("d"));   // "a", the oldest, goes
  EXPECT_FALSE(ids.contains("a"));
  EXPECT_TRUE(ids.contains("b"));
  EXPECT_TRUE(ids.contains("d"));
  EXPECT_EQ(ids.size(), 3u);
  EXPECT_TRUE(ids.insert("a"));  // forgotten: new again
}

TEST(RecentIds, StaysAtItsCapacityHoweverManyIdsGoThrough) {
  RecentIds ids(100);
  for (int i = 0; i < 100000; ++i) ASSERT_TRUE(ids.insert("id-" + std::to_string(i)));
  EXPECT_EQ(ids.size(), 100u);
  EXPECT_TRUE(ids.contains("id-99999"));
  EXPECT_FALSE(ids.contains("id-99899"));
  EXPECT_EQ(RecentIds(0).capacity(), 1u);  // 0 would remember nothing: at least one
}

}  // namespace
}  // namespace comuros
