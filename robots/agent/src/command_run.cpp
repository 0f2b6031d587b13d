#include "comuros/agent/command_run.h"

#include <spdlog/spdlog.h>

namespace comuros::agent {

CommandOutcome run_command(const RobotProfile& robot, const nlohmann::json& world, const CommandRequest& request,
                           LlmPort& llm, ProgramRunner& runner, std::atomic<bool>& cancel) {
  CommandOutcome outcome;
  const auto tell = [&](const std::string& what) {
    if (request.progress) request.progress(what);
  };
  std::string previous_error;
  const RobotProfile& author = request.team_step && robot.team ? *robot.team : robot;
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (cancel.load()) {
      outcome.state = TASK_INTERRUPTED;
      outcome.detail = "stopped before the program ran";
      return outcome;
    }
    auto reply = llm.generate(build_messages(author, world, request.task, previous_error),
                              build_context(author, world, request.task, previous_error));
    if (cancel.load()) {
      outcome.state = TASK_INTERRUPTED;
      outcome.detail = "stopped before the program ran";
      return outcome;
    }
    if (!reply) {
      outcome.state = TASK_FAILED;
      outcome.detail = "no program from the LLM gateway: " + reply.error().message;
      return outcome;
    }
    const std::string program = extract_program(*reply);
    outcome.programs.push_back(program);
    spdlog::info("{}: program (attempt {}):\n{}", robot.name, attempt + 1, program);
    if (attempt == 0) tell("running the program");
    RunOutcome ran = runner.run(program, cancel, request.resume);
    outcome.ran = true;
    outcome.run = ran.run;
    outcome.state = ran.state;
    outcome.detail = ran.detail;
    if (ran.run.status == RunStatus::kInvalid && attempt == 0) {
      previous_error = ran.run.message;
      spdlog::warn("{}: program rejected ({}); asking once more", robot.name, previous_error);
      tell("program rejected, asking for a corrected one");
      continue;
    }
    if (ran.run.status == RunStatus::kInvalid) outcome.detail = "invalid program after one retry: " + ran.run.message;
    return outcome;
  }
  return outcome;
}

}  // namespace comuros::agent
