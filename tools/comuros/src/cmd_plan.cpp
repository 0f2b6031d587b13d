// `comuros plan`: one planning round without robots, printed as JSON:
//   {classification, goals, steps: [{id, assignees, task, depends_on}], valid, problems, warnings, message}
// With --event, the command's plan is taken as started (its steps running)
// and each event is one more (replanning) round; the last round is printed,
// every round under "rounds".
#include "command.h"

#include <cstdio>
#include <set>

#include <nlohmann/json.hpp>

#include "comuros/gateway/gateway.h"
#include "comuros/gateway/model_spec.h"
#include "comuros/service/args.h"
#include "comuros/task_manager/brain.h"
#include "comuros/task_manager/planning_session.h"

namespace comuros::cli {

using nlohmann::json;

namespace {

void fail(const std::string& message) { std::fprintf(stderr, "comuros plan: %s\n", message.c_str()); }

json round_json(const task_manager::PlanningRound& round) {
  std::set<std::string> classes;
  json goals = json::array();
  for (const task_manager::ProposedGoal& g : round.plan.goals) {
    classes.insert(g.classification);
    goals.push_back({{"id", g.id}, {"text", g.text}, {"classification", g.classification}, {"reason", g.reason}, {"steps", g.steps}});
  }
  json steps = json::array();
  for (const task_manager::ProposedStep& s : round.plan.steps) {
    steps.push_back({{"id", s.id}, {"kind", to_string(s.kind)}, {"assignees", s.assignees},
                     {"task", s.kind == STEP_STOP ? std::string("STOP") : s.task}, {"depends_on", s.depends_on},
                     {"resumes", s.resumes}, {"goal", s.goal}});
  }
  json problems = round.problems;
  if (!round.failure.empty()) problems.push_back(round.failure);
  return {{"classification", classes.empty() ? std::string("none") : classes.size() == 1 ? *classes.begin() : std::string("mixed")},
          {"goals", goals}, {"steps", steps}, {"valid", round.valid()}, {"problems", problems},
          {"warnings", round.warnings}, {"message", round.plan.message}, {"attempts", round.attempts}};
}

int plan_command(int argc, char** argv) {
  auto args = service::Args::parse(argc, argv, {"scenario", "say", "event", "llm", "profile", "temperature", "json!"}, 2);
  if (!args) {
    fail(args.error().message);
    return 2;
  }
  if (!args->has("say")) {
    fail("--say TEXT is required (the user's command), e.g. --say \"waffle go to the bottle\"");
    return 2;
  }
  auto scenario = scenario::load(args->get("scenario", "hardware_experiment"));
  if (!scenario) {
    fail(scenario.error().message);
    return 2;
  }
  auto profile = task_manager::parse_profile(args->get("profile", "json"));
  if (!profile) {
    fail("--profile: " + profile.error().message);
    return 2;
  }
  auto spec = gateway::parse_model_spec(args->get("llm", "builtin"));
  if (!spec) {
    fail("--llm: " + spec.error().message);
    return 2;
  }
  auto provider = gateway::default_provider_factory(*spec);
  if (!provider) {
    fail("--llm " + args->get("llm") + ": " + provider.error().message);
    return 2;
  }
  task_manager::BrainOptions options;
  options.profile = *profile;
  if (args->has("temperature")) {
    try {
      options.temperature = std::stod(args->get("temperature"));
    } catch (const std::exception&) {
      fail("--temperature '" + args->get("temperature") + "' is not a number (example: 0.5)");
      return 2;
    }
  }
  const auto ask = [&](const LlmRequest& request) -> Expected<LlmReply> {
    gateway::CompletionRequest completion;
    completion.route = request.route();
    completion.messages = json::parse(request.messages_json());
    completion.schema_json = request.schema_json();
    completion.context = json::parse(request.context_json());
    completion.temperature = request.temperature();
    completion.max_tokens = request.max_tokens();
    completion.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    LlmReply reply;
    auto answer = (*provider)->complete(completion);
    reply.ok(answer.has_value());
    if (answer) reply.content(answer->content);
    else reply.error(answer.error().message);
    return reply;
  };

  task_manager::PlanningSession session(*scenario, options, ask);
  bool ok = session.say(args->get("say"));
  for (const std::string& text : args->values("event")) {
    if (!ok) break;
    ok = session.event(text);
  }
  json rounds = json::array();
  for (const task_manager::SessionRound& round : session.rounds()) rounds.push_back(round_json(round.round));
  json out = rounds.back();
  out["rounds"] = rounds;
  out["valid"] = ok;
  std::printf("%s\n", args->has("json") ? out.dump(2).c_str() : out.dump().c_str());
  return ok ? 0 : 1;
}

const bool registered = register_command(
    "plan", {"plan --scenario FILE --say TEXT [--event TEXT]... [--llm SPEC] [--profile json|comuros-text] [--json]",
             "one planning round without robots (classification, steps, verification)", plan_command});

}  // namespace

}  // namespace comuros::cli
