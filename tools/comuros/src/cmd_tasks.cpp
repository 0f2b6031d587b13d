// comuros tasks / comuros robots: the mission and the robots as the system sees them.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "command.h"
#include "comuros/dds/names.h"
#include "comuros/service/args.h"
#include "comuros/text.h"
#include "live_system.h"

namespace comuros::cli {

namespace {

using nlohmann::json;
using namespace std::chrono_literals;

json mission_json(const Plan& plan) {
  json out = {{"revision", plan.revision()}, {"retired_goals", plan.retired_goals()}, {"goals", json::array()},
              {"tasks", json::array()}};
  for (const PlanGoal& goal : plan.goals()) {
    out["goals"].push_back({{"id", goal.id()}, {"text", goal.text()}, {"classification", goal.classification()},
                            {"assignees", goal.assignees()}, {"status", to_string(goal.state())},
                            {"reason", goal.reason()}, {"steps", goal.steps()}});
  }
  for (const PlanStep& step : plan.steps()) {
    out["tasks"].push_back({{"id", step.id()}, {"kind", to_string(step.kind())}, {"assignees", step.assignees()},
                            {"task", step.task()}, {"depends_on", step.depends_on()}, {"goal", step.goal()},
                            {"status", to_string(step.state())}, {"detail", step.detail()}});
  }
  return out;
}

int tasks_command(int argc, char** argv) {
  auto args = service::Args::parse(argc, argv, {"json!", "timeout"}, 2);
  if (!args) {
    std::fprintf(stderr, "comuros tasks: %s\n", args.error().message.c_str());
    return 2;
  }
  double timeout_s = 3.0;
  if (args->has("timeout") && !parse_seconds(args->get("timeout"), "--timeout", timeout_s)) return 2;
  LiveSystem system("comuros-tasks");
  std::optional<Plan> plan;
  system.wait_until([&] { return (plan = system.observer().plan()).has_value(); },
                    std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000)));
  if (!plan) {
    if (args->has("json")) std::printf("%s\n", json({{"goals", json::array()}, {"tasks", json::array()}}).dump(2).c_str());
    else std::printf("no mission (no task manager answered within %.0f s)\n", timeout_s);
    return args->has("json") ? 0 : 1;
  }
  if (args->has("json")) {
    std::printf("%s\n", mission_json(*plan).dump(2).c_str());
    return 0;
  }
  if (plan->retired_goals() > 0) {
    std::printf("(%u earlier finished goals are no longer listed; the task manager's journal keeps them)\n",
                plan->retired_goals());
  }
  for (const PlanGoal& goal : plan->goals()) {
    std::printf("%-4s %-12s %-12s %s%s\n", goal.id().c_str(), to_string(goal.state()), goal.classification().c_str(),
                goal.text().c_str(), goal.reason().empty() ? "" : ("  (" + goal.reason() + ")").c_str());
    for (const PlanStep& step : plan->steps()) {
      if (step.goal() != goal.id() || step.state() == TASK_CANCELLED) continue;
      std::printf("     %-5s %-12s %-20s %s%s\n", step.id().c_str(), to_string(step.state()),
                  text::join(step.assignees(), "+").c_str(),
                  step.kind() == STEP_STOP ? "STOP" : step.task().c_str(),
                  step.depends_on().empty() ? "" : ("  after " + text::join(step.depends_on(), ", ")).c_str());
    }
  }
  return 0;
}

int robots_command(int argc, char** argv) {
  auto args = service::Args::parse(argc, argv, {"json!", "timeout"}, 2);
  if (!args) {
    std::fprintf(stderr, "comuros robots: %s\n", args.error().message.c_str());
    return 2;
  }
  double timeout_s = 2.0;
  if (args->has("timeout") && !parse_seconds(args->get("timeout"), "--timeout", timeout_s)) return 2;
  LiveSystem system("comuros-robots");
  // Robot states are transient-local: they arrive soon after matching; give everyone the time.
  system.wait_until([] { return false; }, std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000)));
  json robots = json::array();
  for (const auto& [name, state] : system.observer().robots()) {
    json descriptors = json::object();
    for (const KeyValue& pair : state.descriptors()) descriptors[pair.key()] = pair.value();
    robots.push_back({{"robot", name}, {"type", state.type()}, {"pose", {state.pose().x(), state.pose().y(), state.pose().theta()}},
                      {"descriptors", descriptors}, {"carrying", state.carrying()}, {"holding", state.holding()},
                      {"battery", state.battery()}, {"mode", state.mode()}, {"current_task", state.current_task()},
                      {"available", state.available()}});
  }
  if (args->has("json")) {
    std::printf("%s\n", robots.dump(2).c_str());
    return 0;
  }
  if (robots.empty()) std::printf("no robots seen within %.0f s\n", timeout_s);
  for (const json& robot : robots) {
    std::printf("%-12s %-16s (%6.2f, %6.2f) %-6s %-8s %s %s\n", robot["robot"].get<std::string>().c_str(),
                robot["type"].get<std::string>().c_str(), robot["pose"][0].get<double>(), robot["pose"][1].get<double>(),
                robot["mode"].get<std::string>().c_str(), robot["current_task"].get<std::string>().c_str(),
                robot["descriptors"].dump().c_str(),
                robot["carrying"].empty() ? "" : ("carrying " + robot["carrying"].dump()).c_str());
  }
  return 0;
}

}  // namespace

const bool tasks_registered = register_command(
    "tasks", {"tasks [--json] [--timeout S]", "the mission: goals with their steps, assignees, dependencies and status",
              tasks_command});
const bool robots_registered = register_command(
    "robots", {"robots [--json] [--timeout S]", "every robot's live state: pose, descriptors, load, mode, task",
               robots_command});

}  // namespace comuros::cli
