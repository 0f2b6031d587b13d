// Child processes started together and stopped together: each child dies
// with its parent (PR_SET_PDEATHSIG), output goes to a log file per child,
// and stop() ends everything (SIGTERM, then SIGKILL after a grace period).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "comuros/expected.h"

namespace comuros::process {

struct ChildSpec {
  std::string name;                          // unique in the group, used for the log file
  std::filesystem::path executable;
  std::vector<std::string> args;
  std::map<std::string, std::string> env;    // added to (or replacing in) the parent's environment
  int nice = 0;                               // added to the parent's nice value (0..19: a lower priority)
};

struct Child {
  std::string name;
  pid_t pid = -1;
  std::filesystem::path log;
};

class ProcessGroup {
 public:
  explicit ProcessGroup(std::filesystem::path log_dir);
  ~ProcessGroup();  // stop()
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  Expected<Child> start(const ChildSpec& spec);
  // Children that have exited since the last call (name, exit status as from waitpid).
  std::vector<std::pair<std::string, int>> reap();
  void stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));

  const std::vector<Child>& children() const { return children_; }
  const std::filesystem::path& log_dir() const { return log_dir_; }

 private:
  std::filesystem::path log_dir_;
  std::vector<Child> children_;
  std::vector<pid_t> running_;
};

// The directory of the running executable (for finding sibling executables).
std::filesystem::path executable_dir();

}  // namespace comuros::process
