// A child started by ProcessGroup gets stdin, stdout and stderr from its
// parent and nothing else: a parent's DDS sockets (Fast DDS opens them
// without close-on-exec) held open by every child kept their ports taken.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "comuros/ids.h"
#include "comuros/process/process_group.h"

namespace comuros {
namespace {

namespace fs = std::filesystem;

bool exits_within_5_s(process::ProcessGroup& group, const std::string& child) {
  for (int i = 0; i < 500; ++i) {
    for (const auto& [name, status] : group.reap()) {
      if (name == child) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(ProcessGroup, AChildInheritsNoDescriptorButTheStandardThree) {
  int pipe_fds[2];
  ASSERT_EQ(pipe(pipe_fds), 0);  // no O_CLOEXEC, like Fast DDS's sockets
  const int udp = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(udp, 0);
  const fs::path dir = fs::temp_directory_path() / ("comuros-process-group-" + unique_id("t"));
  std::set<std::string> seen;
  {
    process::ProcessGroup group(dir);
    auto child = group.start({"fds", "/bin/sh", {"-c", "ls /proc/$$/fd"}, {}});
    ASSERT_TRUE(child) << child.error().message;
    ASSERT_TRUE(exits_within_5_s(group, "fds"));
    std::ifstream log(child->log);
    for (std::string line; std::getline(log, line);) seen.insert(line);
  }
  close(pipe_fds[0]);
  close(pipe_fds[1]);
  close(udp);
  std::error_code ignored;
  fs::remove_all(dir, ignored);
  EXPECT_TRUE(seen.count("0") == 1 && seen.count("1") == 1 && seen.count("2") == 1);
  for (int fd : {pipe_fds[0], pipe_fds[1], udp}) EXPECT_EQ(seen.count(std::to_string(fd)), 0u) << "fd " << fd << " leaked";
  // What the shell itself may hold open to list the directory is all there is besides.
  EXPECT_LE(seen.size(), 4u);
}

// A child can be started at a lower priority (a co-located robot process
// under the coordinating services); a higher one is refused, clearly.
TEST(ProcessGroup, AChildRunsAtTheNiceValueAskedForAndAHigherPriorityIsRefused) {
  const fs::path dir = fs::temp_directory_path() / ("comuros-process-group-" + unique_id("t"));
  std::string printed;
  {
    process::ProcessGroup group(dir);
    process::ChildSpec spec{"niced", "/bin/sh", {"-c", "cut -d' ' -f19 /proc/$$/stat"}, {}};
    spec.nice = 7;
    auto child = group.start(spec);
    ASSERT_TRUE(child) << child.error().message;
    ASSERT_TRUE(exits_within_5_s(group, "niced"));
    std::ifstream log(child->log);
    std::getline(log, printed);
    spec.name = "raised";
    spec.nice = -5;
    auto refused = group.start(spec);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(refused.error().message.find("out of range"), std::string::npos) << refused.error().message;
  }
  std::error_code ignored;
  fs::remove_all(dir, ignored);
  errno = 0;
  const int own = getpriority(PRIO_PROCESS, 0);
  EXPECT_EQ(printed, std::to_string(std::min(own + 7, 19)));
}

}  // namespace
}  // namespace comuros
