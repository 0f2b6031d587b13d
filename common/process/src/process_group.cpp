#include "comuros/process/process_group.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <thread>

namespace comuros::process {

namespace fs = std::filesystem;

ProcessGroup::ProcessGroup(fs::path log_dir) : log_dir_(std::move(log_dir)) {
  std::error_code ignored;
  fs::create_directories(log_dir_, ignored);
}

ProcessGroup::~ProcessGroup() { stop(); }

Expected<Child> ProcessGroup::start(const ChildSpec& spec) {
  if (!fs::exists(spec.executable)) {
    return make_error(ErrorCode::kNotFound, spec.executable.string() + ": no such executable (is the project built?)");
  }
  if (spec.nice < 0 || spec.nice > 19) {
    return make_error(ErrorCode::kInvalidArgument, spec.name + ": nice " + std::to_string(spec.nice) +
                                                       " is out of range (0 to 19; a child cannot get a higher priority)");
  }
  Child child;
  child.name = spec.name;
  std::string file_name = spec.name;
  std::replace(file_name.begin(), file_name.end(), '/', '_');
  child.log = log_dir_ / (file_name + ".log");
  // Prepare everything before fork: only async-signal-safe calls after it.
  std::vector<std::string> argv_storage;
  argv_storage.push_back(spec.executable.string());
  argv_storage.insert(argv_storage.end(), spec.args.begin(), spec.args.end());
  std::vector<char*> argv;
  for (std::string& arg : argv_storage) argv.push_back(arg.data());
  argv.push_back(nullptr);
  std::map<std::string, std::string> environment;
  for (char** entry = environ; *entry != nullptr; ++entry) {
    const std::string item = *entry;
    const size_t eq = item.find('=');
    if (eq != std::string::npos) environment[item.substr(0, eq)] = item.substr(eq + 1);
  }
  for (const auto& [key, value] : spec.env) environment[key] = value;
  std::vector<std::string> env_storage;
  for (const auto& [key, value] : environment) env_storage.push_back(key + "=" + value);
  std::vector<char*> envp;
  for (std::string& item : env_storage) envp.push_back(item.data());
  envp.push_back(nullptr);
  const int log_fd = ::open(child.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) return make_error(ErrorCode::kFailed, child.log.string() + ": cannot open log: " + std::strerror(errno));
  const pid_t parent = getpid();
  const long max_fd = std::min(sysconf(_SC_OPEN_MAX), 65536L);  // before fork: sysconf is not async-signal-safe
  const pid_t pid = fork();
  if (pid < 0) {
    ::close(log_fd);
    return make_error(ErrorCode::kFailed, std::string("fork failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the parent died before prctl
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
    dup2(log_fd, STDOUT_FILENO);
    dup2(log_fd, STDERR_FILENO);
    // Nothing else of ours reaches the child: a parent with a DDS participant
    // (the benches, the tests' observers) has sockets without close-on-exec,
    // and every child held them open, so its ports stayed taken while the
    // children ran (docs/performance.md, "Per-robot driver topics").
    if (syscall(SYS_close_range, 3U, ~0U, 0U) != 0) {
      for (long fd = 3; fd < max_fd; ++fd) ::close(static_cast<int>(fd));
    }
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    if (spec.nice > 0) (void)nice(spec.nice);  // only lowers the priority: no privilege needed
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  ::close(log_fd);
  child.pid = pid;
  children_.push_back(child);
  running_.push_back(pid);
  return child;
}

std::vector<std::pair<std::string, int>> ProcessGroup::reap() {
  std::vector<std::pair<std::string, int>> exited;
  for (auto it = running_.begin(); it != running_.end();) {
    int status = 0;
    if (waitpid(*it, &status, WNOHANG) == *it) {
      for (const Child& child : children_) {
        if (child.pid == *it) exited.emplace_back(child.name, status);
      }
      it = running_.erase(it);
    } else {
      ++it;
    }
  }
  return exited;
}

void ProcessGroup::stop(std::chrono::milliseconds grace) {
  for (pid_t pid : running_) kill(pid, SIGTERM);
  const auto until = std::chrono::steady_clock::now() + grace;
  while (!running_.empty() && std::chrono::steady_clock::now() < until) {
    reap();
    if (!running_.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (pid_t pid : running_) kill(pid, SIGKILL);
  for (pid_t pid : running_) waitpid(pid, nullptr, 0);
  running_.clear();
}

fs::path executable_dir() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::current_path() : self.parent_path();
}

}  // namespace comuros::process
