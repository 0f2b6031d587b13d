// syscall(SYS_gettid) from the cache (thread_id_cache.h): the kernel's answer
// in every thread and in a forked child; other system calls pass through.
#include <gtest/gtest.h>

#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <thread>
#include <vector>

#include "comuros/dds/thread_id_cache.h"

namespace comuros {
namespace {

// glibc's gettid() makes the system call itself, not through syscall().
TEST(ThreadIdCache, EachThreadGetsItsOwnKernelThreadId) {
  ASSERT_TRUE(dds::thread_ids_cached());
  EXPECT_EQ(syscall(SYS_gettid), gettid());
  EXPECT_EQ(syscall(SYS_gettid), gettid());  // again, from the cache
  std::vector<long> seen(4, 0), expected(4, 0);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    threads.emplace_back([&, i] {
      seen[i] = syscall(SYS_gettid);
      expected[i] = gettid();
    });
  }
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i], expected[i]);
    EXPECT_NE(seen[i], gettid());
  }
}

TEST(ThreadIdCache, AForkedChildGetsItsOwnId) {
  ASSERT_EQ(syscall(SYS_gettid), gettid());  // the parent's id is cached
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(syscall(SYS_gettid) == gettid() ? 0 : 1);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the child saw its parent's thread id";
}

TEST(ThreadIdCache, OtherSystemCallsPassThroughWithTheirArguments) {
  EXPECT_EQ(syscall(SYS_getpid), getpid());
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const char text[] = "abc";
  EXPECT_EQ(syscall(SYS_write, fds[1], text, 3), 3);
  char back[4] = {};
  EXPECT_EQ(syscall(SYS_read, fds[0], back, 3), 3);
  EXPECT_STREQ(back, "abc");
  EXPECT_EQ(syscall(SYS_close, fds[0]), 0);
  EXPECT_EQ(syscall(SYS_close, fds[1]), 0);
  EXPECT_EQ(syscall(SYS_close, fds[1]), -1);  // errno as libc sets it
  EXPECT_EQ(errno, EBADF);
}

}  // namespace
}  // namespace comuros
