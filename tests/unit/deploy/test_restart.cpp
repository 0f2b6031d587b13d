// Restart policies: which exits restart, the backoff, the limit and its reset.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include "comuros/launch/restart.h"

namespace comuros::launch {
namespace {

using std::chrono::milliseconds;

constexpr int exit_code(int code) { return code << 8; }  // the wait status of exit(code)
constexpr int kKilled = 9;                                // the wait status of death by SIGKILL

RestartLimits limits() { return RestartLimits{3, milliseconds(100), milliseconds(350), milliseconds(1000)}; }

TEST(Restart, WaitStatusHelpersMatchTheKernelEncoding) {
  EXPECT_TRUE(exited_successfully(exit_code(0)));
  EXPECT_FALSE(exited_successfully(exit_code(2)));
  EXPECT_FALSE(exited_successfully(kKilled));
  EXPECT_EQ(describe_exit(exit_code(3)), "exited with code 3");
  EXPECT_EQ(describe_exit(kKilled).rfind("killed by signal 9", 0), 0u);
}

TEST(Restart, NoNeverRestarts) {
  RestartTracker tracker({RestartMode::kNo, {}}, limits());
  EXPECT_FALSE(tracker.exited(exit_code(1), milliseconds(10)).restart);
  EXPECT_FALSE(tracker.exited(kKilled, milliseconds(10)).restart);
}

TEST(Restart, OnFailureRestartsFailuresOnly) {
  RestartTracker tracker({RestartMode::kOnFailure, {}}, limits());
  EXPECT_FALSE(tracker.exited(exit_code(0), milliseconds(10)).restart);
  EXPECT_TRUE(tracker.exited(exit_code(1), milliseconds(10)).restart);
  EXPECT_TRUE(tracker.exited(kKilled, milliseconds(10)).restart);
}

TEST(Restart, AlwaysRestartsSuccessesToo) {
  RestartTracker always({RestartMode::kAlways, {}}, limits());
  EXPECT_TRUE(always.exited(exit_code(0), milliseconds(10)).restart);
  RestartTracker unless({RestartMode::kUnlessStopped, {}}, limits());
  EXPECT_TRUE(unless.exited(exit_code(0), milliseconds(10)).restart);
}

TEST(Restart, BackoffDoublesUpToTheCapThenGivesUp) {
  RestartTracker tracker({RestartMode::kAlways, {}}, limits());
  const auto first = tracker.exited(exit_code(1), milliseconds(10));
  const auto second = tracker.exited(exit_code(1), milliseconds(10));
  const auto third = tracker.exited(exit_code(1), milliseconds(10));
  EXPECT_EQ(first.delay, milliseconds(100));
  EXPECT_EQ(second.delay, milliseconds(200));
  EXPECT_EQ(third.delay, milliseconds(350)) << "capped";
  EXPECT_EQ(third.attempt, 3);
  EXPECT_EQ(third.limit, 3);
  const auto fourth = tracker.exited(exit_code(1), milliseconds(10));
  EXPECT_FALSE(fourth.restart);
  EXPECT_NE(fourth.reason.find("gave up after 3 restarts"), std::string::npos) << fourth.reason;
}

TEST(Restart, OnFailureNSetsTheLimit) {
  RestartTracker tracker({RestartMode::kOnFailure, 1}, limits());
  EXPECT_TRUE(tracker.exited(exit_code(1), milliseconds(10)).restart);
  const auto second = tracker.exited(exit_code(1), milliseconds(10));
  EXPECT_FALSE(second.restart);
  EXPECT_NE(second.reason.find("on-failure:1"), std::string::npos) << second.reason;
}

TEST(Restart, ALongRunResetsCountAndDelay) {
  RestartTracker tracker({RestartMode::kAlways, {}}, limits());
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(tracker.exited(exit_code(1), milliseconds(10)).restart);
  const auto after_stable_run = tracker.exited(exit_code(1), milliseconds(1500));
  EXPECT_TRUE(after_stable_run.restart);
  EXPECT_EQ(after_stable_run.attempt, 1);
  EXPECT_EQ(after_stable_run.delay, milliseconds(100));
}

}  // namespace
}  // namespace comuros::launch
