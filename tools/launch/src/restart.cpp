#include "comuros/launch/restart.h"

#include <sys/wait.h>

#include <algorithm>
#include <cstring>

namespace comuros::launch {

bool exited_successfully(int wait_status) { return WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0; }

std::string describe_exit(int wait_status) {
  if (WIFEXITED(wait_status)) return "exited with code " + std::to_string(WEXITSTATUS(wait_status));
  if (WIFSIGNALED(wait_status)) {
    const int signal = WTERMSIG(wait_status);
    return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  }
  return "ended (status " + std::to_string(wait_status) + ")";
}

RestartDecision RestartTracker::exited(int wait_status, std::chrono::milliseconds ran_for) {
  RestartDecision decision;
  if (ran_for >= limits_.stable_after) consecutive_ = 0;
  const bool failed = !exited_successfully(wait_status);
  switch (policy_.mode) {
    case RestartMode::kNo:
      decision.reason = "restart policy \"no\"";
      return decision;
    case RestartMode::kOnFailure:
      if (!failed) {
        decision.reason = "it succeeded and the policy is on-failure";
        return decision;
      }
      break;
    case RestartMode::kAlways:
    case RestartMode::kUnlessStopped:
      break;
  }
  decision.limit = policy_.max_retries.value_or(limits_.max_restarts);
  if (consecutive_ >= decision.limit) {
    decision.reason = "gave up after " + std::to_string(consecutive_) + " restarts in a row (restart: " +
                      to_string(policy_.mode) + (policy_.max_retries ? ":" + std::to_string(decision.limit) : "") + ")";
    return decision;
  }
  ++consecutive_;
  decision.restart = true;
  decision.attempt = consecutive_;
  // first_delay * 2^(attempt-1), capped; computed without overflow.
  std::chrono::milliseconds delay = limits_.first_delay;
  for (int i = 1; i < consecutive_ && delay < limits_.max_delay; ++i) delay *= 2;
  decision.delay = std::min(delay, limits_.max_delay);
  decision.reason = std::string("restart: ") + to_string(policy_.mode);
  return decision;
}

}  // namespace comuros::launch
