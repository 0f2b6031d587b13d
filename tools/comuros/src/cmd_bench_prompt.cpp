// `comuros bench prompt`: prompt size of one planning request as the chat
// history grows and as the team grows, next to the size the original
// implementation's prompt construction would give for the same inputs
// (bench/original_prompt.h). Tokens are estimated as ceil(chars / 4) for
// both sides (bench/tokens.h). In-process: no DDS, no model.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "bench_registry.h"
#include "comuros/bench/machine.h"
#include "comuros/bench/original_prompt.h"
#include "comuros/bench/table.h"
#include "comuros/bench/team_scenario.h"
#include "comuros/bench/tokens.h"
#include "comuros/scenario/scenario.h"
#include "comuros/service/args.h"
#include "comuros/task_manager/belief.h"
#include "comuros/task_manager/history.h"
#include "comuros/task_manager/plan_reader.h"
#include "comuros/task_manager/prompt.h"
#include "comuros/task_manager/text_prompt.h"

namespace comuros::cli {
namespace {

using nlohmann::json;
namespace tmgr = task_manager;

constexpr const char* kUsage = "[--turns 1,10,100] [--teams 3,20,106] [--team-turns N] [--scenario S] [--json FILE|-]";

int usage_error(const std::string& message) { return bench_usage_error("prompt", kUsage, message); }

Expected<std::vector<int>> int_list(const std::string& text, const std::string& option) {
  std::vector<int> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    try {
      size_t used = 0;
      const int value = std::stoi(item, &used);
      if (used != item.size() || value < 1 || value > 100000) throw std::invalid_argument(item);
      out.push_back(value);
    } catch (const std::exception&) {
      return make_error(ErrorCode::kInvalidArgument, "--" + option + ": comma-separated whole numbers >= 1, got '" + text + "'");
    }
  }
  if (out.empty()) return make_error(ErrorCode::kInvalidArgument, "--" + option + ": empty list");
  return out;
}

// One turn of a mission's chat: the user's command, the task manager's plan
// answer and the robot's completion report, worded like the original's logs.
std::vector<tmgr::ChatTurn> turn_messages(int index, const std::string& robot) {
  const std::string place = index % 2 == 0 ? "dock_1" : "dock_2";
  const std::string goal = "g" + std::to_string(index);
  return {{"user", "user", robot + " go to " + place},
          {"task_manager", "task_manager",
           "Goal " + goal + " (independent): " + goal + ".s1 " + robot + ": go to " + place + ". Dispatched."},
          {"robot", robot, "TASK COMPLETED: go to " + place + " (" + goal + ".s1)"}};
}

struct Point {
  int turns = 0;
  int robots = 0;
  size_t ours_json = 0, ours_text = 0, original = 0;  // estimated tokens
  size_t ours_json_chars = 0, original_chars = 0;
};

// The planning request after `turns` earlier turns: each earlier command is a
// completed goal with one completed step (what the mission holds by then),
// and the chat history holds its three messages.
Point measure(const scenario::Scenario& scenario, int turns, const tmgr::HistoryLimits& limits) {
  tmgr::Belief belief(scenario, true);
  tmgr::PlanningInput input;
  input.robots = belief.robots_json([](const std::string&) { return std::string(); });
  input.objects = belief.objects_json();
  input.places = scenario::places_json(scenario);
  input.scenario_rules = scenario.task_specific_rules;
  input.scenario_rules.insert(input.scenario_rules.end(), scenario.task_replanning_rules.begin(),
                              scenario.task_replanning_rules.end());
  tmgr::ChatHistory history(limits);
  std::vector<tmgr::ChatTurn> all;
  for (int i = 1; i <= turns; ++i) {
    const std::string robot = scenario.robots[static_cast<size_t>(i) % scenario.robots.size()].name;
    const std::string goal = "g" + std::to_string(i);
    const auto messages = turn_messages(i, robot);
    input.goals.push_back({{"id", goal}, {"text", messages[0].text}, {"assignees", json::array({robot})},
                           {"classification", "independent"}, {"status", "COMPLETED"}});
    input.steps.push_back({{"id", goal + ".s1"}, {"goal", goal}, {"kind", "task"}, {"assignees", json::array({robot})},
                           {"task", messages[0].text.substr(robot.size() + 1)}, {"status", "COMPLETED"}});
    for (const tmgr::ChatTurn& message : messages) {
      history.add(message);
      all.push_back(message);
    }
  }
  input.command = scenario.robots.front().name + " go to dock_1";
  input.history = history.recent();
  input.history_summary = history.summary();
  Point point;
  point.turns = turns;
  point.robots = static_cast<int>(scenario.robots.size());
  const json ours = tmgr::planning_messages(input);
  // Structured outputs send the schema with the request: counted as prompt.
  point.ours_json_chars = bench::message_chars(ours) + tmgr::plan_schema().dump().size();
  point.ours_json = bench::estimate_message_tokens(ours) + bench::estimate_tokens(tmgr::plan_schema().dump());
  point.ours_text = bench::estimate_message_tokens(tmgr::text_planning_messages(input));
  const json original = bench::original_planning_messages(input, all);
  point.original_chars = bench::message_chars(original);
  point.original = bench::estimate_message_tokens(original);
  return point;
}

json point_json(const Point& p) {
  return {{"turns", p.turns},
          {"robots", p.robots},
          {"ours_json_tokens", p.ours_json},
          {"ours_text_tokens", p.ours_text},
          {"original_tokens", p.original},
          {"ours_json_chars", p.ours_json_chars},
          {"original_chars", p.original_chars},
          {"ours_smaller", p.ours_json < p.original && p.ours_text < p.original}};
}

int bench_prompt(int argc, char** argv) {
  auto args = service::Args::parse(argc, argv, {"turns", "teams", "team-turns", "scenario", "json"}, 3);
  if (!args) return usage_error(args.error().message);
  auto turns = int_list(args->get("turns", "1,10,100"), "turns");
  if (!turns) return usage_error(turns.error().message);
  auto teams = int_list(args->get("teams", "3,20,106"), "teams");
  if (!teams) return usage_error(teams.error().message);
  auto team_turns = int_list(args->get("team-turns", "1"), "team-turns");
  if (!team_turns || team_turns->size() != 1) return usage_error("--team-turns: one whole number >= 1");
  const bench::MachineInfo machine = bench::machine_info();
  const std::string scenario_spec = args->get("scenario", "hardware_experiment");
  auto base = scenario::load(scenario_spec);
  if (!base) return usage_error(base.error().message);
  const tmgr::HistoryLimits limits;  // the task manager's defaults (--history-turns 20)

  json history_series = json::array();
  bench::Table table({"series", "turns", "robots", "ours json", "ours text", "original", "ours/original", "vs first"});
  size_t first = 0;
  bool bounded = true, smaller = true;
  for (const int count : *turns) {
    const Point p = measure(*base, count, limits);
    if (first == 0) first = p.ours_json;
    const double growth = static_cast<double>(p.ours_json) / static_cast<double>(first);
    bounded = bounded && growth <= 1.5;
    smaller = smaller && p.ours_json < p.original && p.ours_text < p.original;
    json row = point_json(p);
    row["ours_json_vs_first"] = growth;
    history_series.push_back(row);
    table.add({"history", std::to_string(p.turns), std::to_string(p.robots), std::to_string(p.ours_json),
               std::to_string(p.ours_text), std::to_string(p.original),
               bench::fixed(static_cast<double>(p.ours_json) / static_cast<double>(p.original), 2), bench::fixed(growth, 2)});
  }
  json team_series = json::array();
  const auto scratch = std::filesystem::temp_directory_path() / ("comuros-bench-prompt-" + std::to_string(getpid()));
  for (const int robots : *teams) {
    auto dir = bench::write_team_scenario(scratch / std::to_string(robots), {robots, "mixed"});
    if (!dir) return usage_error(dir.error().message);
    auto team = scenario::load((*dir / "scenario.json").string());
    if (!team) {
      std::filesystem::remove_all(scratch);
      return usage_error(team.error().message);
    }
    const Point p = measure(*team, team_turns->front(), limits);
    smaller = smaller && p.ours_json < p.original && p.ours_text < p.original;
    team_series.push_back(point_json(p));
    table.add({"team", std::to_string(p.turns), std::to_string(p.robots), std::to_string(p.ours_json),
               std::to_string(p.ours_text), std::to_string(p.original),
               bench::fixed(static_cast<double>(p.ours_json) / static_cast<double>(p.original), 2), "-"});
  }
  std::filesystem::remove_all(scratch);

  const json result = {
      {"benchmark", "prompt"},
      {"machine", bench::to_json(machine)},
      {"estimator", "ceil(chars / 4) over every message content (and the JSON schema sent with the json profile)"},
      {"scenario", base->name},
      {"history_limits", {{"recent_turns", limits.recent_turns}, {"max_turn_chars", limits.max_turn_chars}}},
      {"history", history_series},
      {"team", team_series},
      {"targets", {{"bounded_1_5x", bounded}, {"smaller_than_original", smaller}}}};
  const std::string text = "prompt size, estimated tokens (ceil(chars/4)); " + bench::describe(machine) + "\n" +
                           table.render() + "target: at most 1.5x of the first point at the last (" +
                           (bounded ? "met" : "MISSED") + "), smaller than the original everywhere (" +
                           (smaller ? "met" : "MISSED") + ")\n";
  return emit_result("prompt", result, text, args->get("json"));
}

const bool registered = register_benchmark(
    "prompt", {kUsage, "prompt tokens of one planning request as history and team grow, against the original's", bench_prompt});

}  // namespace
}  // namespace comuros::cli
