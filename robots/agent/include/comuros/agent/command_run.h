// One command, start to end, without threads or DDS: ask the LLM (route
// robot_code) for a program over the robot's primitives, check and run it; an
// invalid program (syntax, unknown name, bad arguments) gets exactly one more
// request carrying the exact error. Used by AgentCore and `comuros robot run`.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <comuros_idl/Task.h>
#include <nlohmann/json.hpp>

#include "comuros/agent/prompt.h"
#include "comuros/agent/runner.h"
#include "comuros/expected.h"

namespace comuros::agent {

// The LLM gateway as the agent uses it: returns the reply's content.
class LlmPort {
 public:
  virtual ~LlmPort() = default;
  virtual Expected<std::string> generate(const nlohmann::json& messages, const nlohmann::json& context) = 0;
};

struct CommandOutcome {
  TaskState state = TASK_FAILED;     // COMPLETED | FAILED | INTERRUPTED (before or while running)
  std::string detail;                // summary on COMPLETED, the reason otherwise
  std::vector<std::string> programs; // every program the model wrote, in order (at most 2)
  RunResult run;                     // the last run (empty when no program ran)
  bool ran = false;                  // a program was started
};

struct CommandRequest {
  std::string task;
  bool resume = false;  // the step resumes interrupted work (ProgramRunner::run)
  bool team_step = false;  // a coordinated step: written for the robot's team when it has one
  // Told when the run moves on: "running the program", "program rejected, ...".
  std::function<void(const std::string&)> progress;
};

CommandOutcome run_command(const RobotProfile& robot, const nlohmann::json& world, const CommandRequest& request,
                           LlmPort& llm, ProgramRunner& runner, std::atomic<bool>& cancel);

}  // namespace comuros::agent
