// When a service that exited is started again: its compose restart policy,
// with an exponential backoff and a limit on consecutive restarts, so a
// service that cannot start (bad configuration) does not spin forever.
#pragma once

#include <chrono>
#include <string>

#include "comuros/launch/compose.h"

namespace comuros::launch {

struct RestartLimits {
  int max_restarts = 5;                           // consecutive, when the policy gives no on-failure:N
  std::chrono::milliseconds first_delay{500};     // doubled after each consecutive restart ...
  std::chrono::milliseconds max_delay{8000};      // ... up to this
  std::chrono::milliseconds stable_after{10000};  // a run this long resets the count and the delay
};

struct RestartDecision {
  bool restart = false;
  std::chrono::milliseconds delay{0};
  int attempt = 0;     // 1 for the first restart in a row
  int limit = 0;
  std::string reason;  // why not, or which policy restarts it
};

class RestartTracker {
 public:
  RestartTracker(RestartPolicy policy, RestartLimits limits) : policy_(policy), limits_(limits) {}

  // `wait_status` as from waitpid; `ran_for` how long the process lived.
  RestartDecision exited(int wait_status, std::chrono::milliseconds ran_for);

 private:
  RestartPolicy policy_;
  RestartLimits limits_;
  int consecutive_ = 0;
};

// "exited with code 3", "killed by signal 9 (Killed)".
std::string describe_exit(int wait_status);
bool exited_successfully(int wait_status);

}  // namespace comuros::launch
