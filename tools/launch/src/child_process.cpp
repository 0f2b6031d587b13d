#include "comuros/launch/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cstring>

extern char** environ;

namespace comuros::launch {

std::map<std::string, std::string> current_environment() {
  std::map<std::string, std::string> environment;
  for (char** entry = environ; *entry != nullptr; ++entry) {
    const std::string item = *entry;
    const size_t eq = item.find('=');
    if (eq != std::string::npos) environment[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return environment;
}

Expected<ChildProcess> ChildProcess::spawn(const ChildCommand& command) {
  // Everything is prepared before fork: only async-signal-safe calls after it.
  std::vector<std::string> argv_storage{command.program.string()};
  argv_storage.insert(argv_storage.end(), command.args.begin(), command.args.end());
  std::vector<char*> argv;
  for (std::string& arg : argv_storage) argv.push_back(arg.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_storage;
  for (const auto& [key, value] : command.environment) env_storage.push_back(key + "=" + value);
  std::vector<char*> envp;
  for (std::string& item : env_storage) envp.push_back(item.data());
  envp.push_back(nullptr);
  const char* working_dir = command.working_dir.empty() ? nullptr : command.working_dir.c_str();

  int pipe_fds[2];
  if (pipe2(pipe_fds, O_CLOEXEC) != 0) return make_error(ErrorCode::kFailed, std::string("pipe: ") + std::strerror(errno));
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    const int saved = errno;
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    return make_error(ErrorCode::kFailed, std::string("fork: ") + std::strerror(saved));
  }
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the launcher died before prctl
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
    dup2(pipe_fds[1], STDOUT_FILENO);
    dup2(pipe_fds[1], STDERR_FILENO);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);
    if (working_dir != nullptr && chdir(working_dir) != 0) {
      static const char message[] = "comuros launch: cannot enter the service's working_dir\n";
      (void)!write(STDERR_FILENO, message, sizeof(message) - 1);
      _exit(127);
    }
    execve(argv[0], argv.data(), envp.data());
    static const char message[] = "comuros launch: exec failed\n";
    (void)!write(STDERR_FILENO, message, sizeof(message) - 1);
    _exit(127);
  }
  // Also from the parent, so signalling the group cannot race the child's setpgid.
  setpgid(pid, pid);
  ::close(pipe_fds[1]);
  fcntl(pipe_fds[0], F_SETFL, fcntl(pipe_fds[0], F_GETFL) | O_NONBLOCK);
  return ChildProcess(pid, pipe_fds[0]);
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept : pid_(other.pid_), output_fd_(other.output_fd_) {
  other.pid_ = -1;
  other.output_fd_ = -1;
}

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    close_output();
    pid_ = other.pid_;
    output_fd_ = other.output_fd_;
    other.pid_ = -1;
    other.output_fd_ = -1;
  }
  return *this;
}

ChildProcess::~ChildProcess() { close_output(); }

void ChildProcess::close_output() {
  if (output_fd_ >= 0) ::close(output_fd_);
  output_fd_ = -1;
}

void ChildProcess::signal(int number) const {
  if (pid_ <= 0) return;
  // The group first (a service that forked helpers); the pid itself in case it left the group.
  kill(-pid_, number);
  kill(pid_, number);
}

}  // namespace comuros::launch
