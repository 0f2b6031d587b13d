// One service process: started with its output (stdout and stderr together)
// on a pipe the launcher reads, in its own process group (so a terminal's
// Ctrl-C reaches only the launcher, which then stops everything in order),
// and with PR_SET_PDEATHSIG so it dies if the launcher is killed.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "comuros/expected.h"

namespace comuros::launch {

struct ChildCommand {
  std::filesystem::path program;                  // resolved executable
  std::vector<std::string> args;                  // argv[1..]
  std::map<std::string, std::string> environment; // the complete environment
  std::string working_dir;                        // "" = the launcher's
};

class ChildProcess {
 public:
  // Must be called from the thread that lives as long as the child should:
  // Linux sends the death signal when the *thread* that forked exits.
  static Expected<ChildProcess> spawn(const ChildCommand& command);

  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();  // closes the pipe; does not kill (the supervisor decides)

  pid_t pid() const { return pid_; }
  int output_fd() const { return output_fd_; }  // non-blocking; -1 once closed
  void close_output();
  // Sends `signal` to the child's whole process group.
  void signal(int signal) const;

 private:
  ChildProcess(pid_t pid, int fd) : pid_(pid), output_fd_(fd) {}
  pid_t pid_ = -1;
  int output_fd_ = -1;
};

// The launcher's environment as a map (the base every child starts from).
std::map<std::string, std::string> current_environment();

}  // namespace comuros::launch
