// `comuros bench scale --robots N`: a generated team of N robots (N agents
// and N sim drivers, each its own process, plus world sim, gateway,
// classifier and task manager) with the builtin model. Measures
//  - discovery: launch -> the task manager answers a probe command it holds
//    until every robot has reported a state (the task manager's own view),
//    and launch -> this process has seen every service ready and every robot;
//  - idle: CPU of all children over a quiet window (% of one core), and RSS
//    per agent and per driver (VmRSS);
//  - dispatch to all, over --rounds rounds (p50 and spread): one command
//    giving every robot a short hop -> every robot reported IN_PROGRESS (and
//    the first driver goal of each robot); the next round starts once every
//    robot finished its hop;
//  - first, the same figures for bare DDS participants, as many as the
//    system's processes (bench_dds_baseline.h), unless --no-dds-baseline.
#include <algorithm>
#include <cstdlib>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <map>
#include <mutex>
#include <thread>

#include "bench_dds_baseline.h"
#include "bench_discovery_server.h"
#include "bench_processes.h"
#include "bench_registry.h"
#include "comuros/bench/machine.h"
#include "comuros/bench/process_usage.h"
#include "comuros/bench/stats.h"
#include "comuros/bench/table.h"
#include "comuros/bench/team_scenario.h"
#include "comuros/dds/driver_topic_readers.h"
#include "comuros/clock.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/writer.h"
#include "comuros/ids.h"
#include "comuros/service/args.h"
#include "mission_observer.h"
#include "system_launcher.h"

namespace comuros::cli {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr const char* kUsage =
    "--robots N [--rounds R] [--idle-s S] [--timeout S] [--lease-ms MS] [--discovery-server] [--no-dds-baseline] [--robot-nice N] "
    "[--logs DIR] [--json FILE|-]";

int usage_error(const std::string& message) { return bench_usage_error("scale", kUsage, message); }

int fail(const std::string& message, const process::ProcessGroup& group) {
  return bench_failure("scale", message, group.log_dir().string());
}

// First assignment, IN_PROGRESS status and driver goal per robot after a
// moment (an agent reports IN_PROGRESS as soon as it takes an assignment, so
// the two tell the task manager's share from the agents').
class FirstArrivals {
 public:
  FirstArrivals(dds::Participant& participant, const std::vector<std::string>& robots)
      : statuses_(participant, topics::kTaskStatus, [this](const TaskStatus& status) {
          if (status.state() == TASK_IN_PROGRESS) note(in_progress_, status.robot());
          if (status.state() != TASK_IN_PROGRESS && status.state() != TASK_PENDING) note(finished_, status.robot());
        }),
        assignments_(participant, topics::kTaskAssignment,
                     [this](const TaskAssignment& assignment) { note(assigned_, assignment.robot()); }),
        goals_(participant, robots, &topics::DriverTopics::goal,
               [this](const DriverGoal& goal) { note(goals_at_, goal.robot()); }),
        // The task manager's planner reply: when the plan was made, and how
        // long the gateway's model took (the builtin planner's share).
        replies_(participant, topics::kLlmReply, [this](const LlmReply& reply) {
          if (reply.header().client_id() != "task-manager") return;
          const auto now = Clock::now();
          std::lock_guard<std::mutex> lock(mutex_);
          if (since_ && now > *since_ && !planned_at_) {
            planned_at_ = now;
            planner_s_ = reply.latency_s();
          }
        }) {}

  void start(Clock::time_point since) {
    std::lock_guard<std::mutex> lock(mutex_);
    since_ = since;
    in_progress_.clear();
    finished_.clear();
    assigned_.clear();
    goals_at_.clear();
    planned_at_.reset();
    planner_s_ = 0.0;
  }
  // When the first planner reply after start() arrived here, and the model's own time (s).
  std::optional<std::pair<Clock::time_point, double>> planned() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!planned_at_) return std::nullopt;
    return std::make_pair(*planned_at_, planner_s_);
  }
  // Waits until `count` robots reported IN_PROGRESS; returns the arrivals so far either way.
  std::map<std::string, Clock::time_point> wait_in_progress(size_t count, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, timeout, [&] { return in_progress_.size() >= count; });
    return in_progress_;
  }
  // Waits until `count` robots ended their step (any final state); false on timeout.
  bool wait_finished(size_t count, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return finished_.size() >= count; });
  }
  std::map<std::string, Clock::time_point> goals() {
    std::lock_guard<std::mutex> lock(mutex_);
    return goals_at_;
  }
  std::map<std::string, Clock::time_point> assignments() {
    std::lock_guard<std::mutex> lock(mutex_);
    return assigned_;
  }

 private:
  void note(std::map<std::string, Clock::time_point>& first, const std::string& robot) {
    const auto now = Clock::now();
    std::lock_guard<std::mutex> lock(mutex_);
    if (since_ && now > *since_ && first.count(robot) == 0) {
      first[robot] = now;
      changed_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<Clock::time_point> since_;
  std::map<std::string, Clock::time_point> in_progress_, finished_, assigned_, goals_at_;
  std::optional<Clock::time_point> planned_at_;
  double planner_s_ = 0.0;
  dds::Reader<TaskStatus> statuses_;
  dds::Reader<TaskAssignment> assignments_;
  dds::DriverTopicReaders<DriverGoal> goals_;
  dds::Reader<LlmReply> replies_;
};

// Agents and drivers are counted together, each service on its own.
std::string child_kind(const std::string& name) {
  if (name.rfind("robot-agent/", 0) == 0) return "agents";
  if (name.rfind("driver-sim/", 0) == 0) return "drivers";
  return name;
}

// One round of the dispatch: what the bench saw after one command.
struct RoundFigures {
  size_t robots_in_progress() const { return in_progress_ms.size(); }
  // The last robot's IN_PROGRESS (a figure of complete rounds only).
  double all_in_progress_ms() const {
    return in_progress_ms.empty() ? 0.0 : *std::max_element(in_progress_ms.begin(), in_progress_ms.end());
  }
  double plan_ms = -1.0;             // the planner's reply seen here; -1: not seen
  double planner_model_ms = -1.0;    // of which the model's own time
  double after_plan_ms = 0.0;        // the planner's reply -> the last IN_PROGRESS
  double window_s = 0.0;
  CpuUse cpu;                        // every child, command -> last IN_PROGRESS
  CpuUse moving_cpu;                 // every child, last IN_PROGRESS -> every robot ended its hop
  std::vector<double> in_progress_ms, goal_ms, assigned_ms, reaction_ms;  // per robot
  std::string answer;
};

// Each round's hop, out along both axes and back (m): longer than the goal
// tolerance (0.3 m), so that no robot is already there.
constexpr double kHop = 0.5;

int bench_scale(int argc, char** argv) {
  auto args = service::Args::parse(argc, argv,
                                   {"robots", "rounds", "idle-s", "timeout", "lease-ms", "discovery-server!",
                                    "no-dds-baseline!", "robot-nice", "logs", "json"},
                                   3);
  if (!args) return usage_error(args.error().message);
  int robots = 0, rounds = 5;
  double idle_s = 10.0, timeout_s = 180.0;
  int lease_ms = 0;  // 0: the participants' default (COMUROS_LEASE_MS or 2 s)
  int robot_nice = 0;  // agents and drivers at a lower priority than the services (one host for all)
  try {
    robots = std::stoi(args->get("robots", "0"));
    rounds = std::stoi(args->get("rounds", "5"));
    robot_nice = std::stoi(args->get("robot-nice", "0"));
    lease_ms = std::stoi(args->get("lease-ms", "0"));
    idle_s = std::stod(args->get("idle-s", "10"));
    timeout_s = std::stod(args->get("timeout", "180"));
  } catch (const std::exception&) {
    return usage_error("--robots, --rounds, --idle-s, --timeout, --lease-ms and --robot-nice take numbers");
  }
  if (robots < 1 || robots > 500) return usage_error("--robots N: a team of 1 to 500 robots is required");
  if (rounds < 1 || rounds > 50) return usage_error("--rounds: 1 to 50 dispatch rounds");
  if (idle_s < 1.0) return usage_error("--idle-s: at least 1 s");
  if (robot_nice < 0 || robot_nice > 19) return usage_error("--robot-nice: 0 to 19 (a lower priority only)");
  if (lease_ms != 0 && (lease_ms < 300 || lease_ms > 600000)) return usage_error("--lease-ms: 300 to 600000");
  const bool discovery_server = args->has("discovery-server");
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
  const bench::MachineInfo machine = bench::machine_info();

  process::ProcessGroup group(bench_log_dir("scale", args->get("logs")));
  auto dir = bench::write_team_scenario(group.log_dir() / "scenario", {robots, "diff_drive"});
  if (!dir) return fail(dir.error().message, group);
  auto scenario = scenario::load((*dir / "scenario.json").string());
  if (!scenario) return fail(scenario.error().message, group);

  // Discovery settings go to the children and to this process alike.
  if (lease_ms != 0) setenv("COMUROS_LEASE_MS", std::to_string(lease_ms).c_str(), 1);
  std::map<std::string, std::string> discovery_env;
  if (discovery_server) {
    auto server = start_discovery_server(group, std::chrono::milliseconds(lease_ms != 0 ? lease_ms : 2000));
    if (!server) return fail(server.error().message, group);
    discovery_env = server->env();
    for (const auto& [name, value] : discovery_env) setenv(name.c_str(), value.c_str(), 1);
  }
  dds::ParticipantOptions options = bench_participant_options("scale");
  dds::Participant participant(options);
  MissionObserver observer(participant, {});
  FirstArrivals arrivals(participant, scenario->robot_names());
  dds::Writer<UserCommand> commands(participant, topics::kUserCommand);
  auto send = [&](const std::string& text) -> Expected<UserCommand> {
    UserCommand command;
    command.id(unique_id("bench"));
    command.kind(COMMAND_SAY);
    command.source("user");
    command.text(text);
    command.stamp(wall_now_s());
    if (Status written = commands.write(command); !written) return written.error();
    return command;
  };
  auto answer_to = [&](const std::string& id) -> std::optional<ChatRecord> {
    for (const ChatRecord& record : observer.chat()) {
      // "Waiting for ... to report a state" is the hold notice, not the answer.
      if (record.role == "task_manager" && record.ref == id && record.text.rfind("Waiting for ", 0) != 0) return record;
    }
    return std::nullopt;
  };

  // The raw DDS baseline first, with as many processes as the system (its
  // children but the discovery server, which both use) and the same settings.
  auto child_env = bench_child_env(options);
  child_env.insert(discovery_env.begin(), discovery_env.end());
  if (lease_ms != 0) child_env["COMUROS_LEASE_MS"] = std::to_string(lease_ms);
  SystemOptions system{(*dir / "scenario.json").string(), "builtin", child_env, "", {}};
  std::vector<process::ChildSpec> system_children = system_specs(group.log_dir(), *scenario, system);
  std::optional<DdsBaseline> baseline;
  if (!args->has("no-dds-baseline")) {
    DdsBaselineOptions baseline_options;
    baseline_options.addressed = scenario->robot_names();
    baseline_options.other_peers = static_cast<int>(system_children.size()) - robots;
    baseline_options.idle_window = std::chrono::milliseconds(static_cast<int64_t>(idle_s * 1000));
    baseline_options.timeout = timeout;
    baseline_options.child_env = child_env;
    baseline_options.shared = group.children();
    auto measured = measure_dds_baseline(participant, group.log_dir() / "dds-baseline", baseline_options);
    if (!measured) return fail("raw DDS baseline: " + measured.error().message, group);
    baseline = *measured;
    std::this_thread::sleep_for(3s);  // the peers' participants leave the server and this process
  }

  // Discovery. The task manager holds a command until every robot reported
  // (at most its --robot-wait, 10 s), so its answer to a probe sent at once
  // marks when it saw all N.
  const auto launch = Clock::now();
  for (process::ChildSpec& spec : system_children) {
    if (child_kind(spec.name) == "agents" || child_kind(spec.name) == "drivers") spec.nice = robot_nice;
    if (auto started = group.start(spec); !started) return fail(started.error().message, group);
  }
  const double spawn_ms = ms_between(launch, Clock::now());
  // A child that died (the discovery server's assertion, docs/dds.md) is said at once, not at the timeout.
  while (!commands.wait_for_readers(1, 200ms)) {
    if (Status alive = no_child_exited(group); !alive) return fail(alive.error().message, group);
    if (Clock::now() - launch >= timeout) return fail("the task manager's command reader never matched", group);
  }
  auto probe = send("hello");
  if (!probe) return fail(probe.error().message, group);
  // Matching is asymmetric: our writer may see the task manager's reader
  // before that reader accepts our writer, and the volatile probe is then
  // lost. Re-send it (same id: the task manager ignores repeats) every 200 ms.
  std::optional<ChatRecord> probe_answer;
  auto resend_at = Clock::now() + 200ms;
  while (!(probe_answer = answer_to(probe->id())) && Clock::now() - launch < timeout) {
    if (Status alive = no_child_exited(group); !alive) return fail(alive.error().message, group);
    if (Clock::now() >= resend_at) {
      (void)commands.write(*probe);
      resend_at = Clock::now() + 200ms;
    }
    std::this_thread::sleep_for(20ms);
  }
  if (!probe_answer) return fail("the task manager did not answer the probe command", group);
  const double tm_sees_all_ms = ms_between(launch, Clock::now());
  std::string tm_missing;
  for (const ChatRecord& record : observer.chat()) {
    if (record.role == "task_manager" && record.text.find("planning without them") != std::string::npos) tm_missing = record.text;
  }
  if (Status ready = wait_until_ready(group, observer, *scenario, timeout, [] { return true; }); !ready) {
    return fail(ready.error().message, group);
  }
  const double all_ready_ms = ms_between(launch, Clock::now());

  // Idle: nothing to do; every child's CPU over the window, and memory.
  std::this_thread::sleep_for(2s);  // let start-up work (discovery bursts) end
  const auto idle_cpu_before = cpu_seconds_now(group.children());
  const auto idle_start = Clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int64_t>(idle_s * 1000)));
  const double idle_window_s = ms_between(idle_start, Clock::now()) / 1000.0;
  const CpuUse idle_cpu = cpu_since(group.children(), idle_cpu_before, idle_window_s, child_kind);
  std::vector<double> agent_rss_mb, driver_rss_mb;
  json services_rss = json::object();
  for (const process::Child& child : group.children()) {
    const double mb = static_cast<double>(bench::rss_kb(child.pid).value_or(0)) / 1024.0;
    const std::string kind = child_kind(child.name);
    if (kind == "agents") agent_rss_mb.push_back(mb);
    else if (kind == "drivers") driver_rss_mb.push_back(mb);
    else services_rss[child.name] = mb;
  }

  // Dispatch to all, `rounds` times: one command with one clause per robot,
  // a short hop (0.7 m, about 3.5 s at 0.2 m/s) out and back in turn, so
  // every round starts from idle robots; the next round waits until every
  // robot ended its step and the world is quiet again.
  std::vector<RoundFigures> measured_rounds;
  for (int round = 0; round < rounds; ++round) {
    const double offset = round % 2 == 0 ? kHop : 0.0;
    std::string text;
    for (const scenario::RobotSpec& robot : scenario->robots) {
      text += (text.empty() ? "" : "; ") + robot.name + " go to (" + bench::fixed(robot.start[0] + offset, 1) + ", " +
              bench::fixed(robot.start[1] + offset, 1) + ")";
    }
    arrivals.start(Clock::now());
    const auto cpu_before = cpu_seconds_now(group.children());
    const auto round_start = Clock::now();
    auto dispatch = send(text);
    if (!dispatch) return fail(dispatch.error().message, group);
    const auto in_progress = arrivals.wait_in_progress(static_cast<size_t>(robots), timeout);
    // How busy the machine was meanwhile: a dispatch slower than its CPU over
    // two cores waits on something; one close to it is compute-bound.
    RoundFigures figures;
    figures.window_s = ms_between(round_start, Clock::now()) / 1000.0;
    figures.cpu = cpu_since(group.children(), cpu_before, figures.window_s, child_kind);
    const auto assignments = arrivals.assignments();
    for (const auto& [robot, at] : in_progress) {
      figures.in_progress_ms.push_back(ms_between(round_start, at));
      if (const auto assigned = assignments.find(robot); assigned != assignments.end()) {
        figures.reaction_ms.push_back(ms_between(assigned->second, at));
      }
    }
    for (const auto& [robot, at] : arrivals.goals()) figures.goal_ms.push_back(ms_between(round_start, at));
    for (const auto& [robot, at] : assignments) figures.assigned_ms.push_back(ms_between(round_start, at));
    // The plan (the command to the task manager, its planning request, the
    // model, the reply), and what the system does with it (checks,
    // assignments, each agent's program, IN_PROGRESS back).
    if (const auto planned = arrivals.planned()) {
      figures.plan_ms = ms_between(round_start, planned->first);
      figures.planner_model_ms = planned->second * 1000.0;
      for (const auto& [robot, at] : in_progress) {
        figures.after_plan_ms = std::max(figures.after_plan_ms, ms_between(planned->first, at));
      }
    }
    if (const std::optional<ChatRecord> answer = answer_to(dispatch->id())) figures.answer = answer->text.substr(0, 300);
    if (figures.robots_in_progress() != static_cast<size_t>(robots)) {
      measured_rounds.push_back(std::move(figures));
      break;  // a robot never took its step: the next round would not start from idle
    }
    // The team in motion: every child's CPU from the last IN_PROGRESS until
    // every robot ended its hop.
    const auto moving_cpu_before = cpu_seconds_now(group.children());
    const auto moving_start = Clock::now();
    if (!arrivals.wait_finished(static_cast<size_t>(robots), timeout)) {
      if (Status alive = no_child_exited(group); !alive) return fail(alive.error().message, group);
      return fail("round " + std::to_string(round + 1) + ": not every robot finished its hop within the timeout", group);
    }
    const double moving_s = ms_between(moving_start, Clock::now()) / 1000.0;
    figures.moving_cpu = cpu_since(group.children(), moving_cpu_before, moving_s, child_kind);
    measured_rounds.push_back(std::move(figures));
    if (round + 1 < rounds) std::this_thread::sleep_for(1s);  // the last states and the world's final samples
  }
  group.stop();

  const bench::Summary agents = bench::summarize(agent_rss_mb), drivers = bench::summarize(driver_rss_mb);
  // Over the rounds: each round's figure once (p50 and spread); per robot:
  // every robot of every round.
  std::vector<double> round_all_ms, round_plan_ms, round_model_ms, round_after_plan_ms, round_cpu_ms, round_cpu_percent,
      round_window_s, in_progress_ms, goal_ms, assigned_ms, reaction_ms;
  std::map<std::string, double> cpu_by_kind;  // mean over the rounds
  std::vector<double> round_moving_percent;
  std::map<std::string, double> moving_by_kind;  // mean over the complete rounds
  json per_round = json::array();
  bool all_in_progress = static_cast<int>(measured_rounds.size()) == rounds;
  for (const RoundFigures& figures : measured_rounds) {
    const bool complete = figures.robots_in_progress() == static_cast<size_t>(robots);
    all_in_progress = all_in_progress && complete;
    if (complete) round_all_ms.push_back(figures.all_in_progress_ms());
    if (figures.plan_ms >= 0.0) {
      round_plan_ms.push_back(figures.plan_ms);
      round_model_ms.push_back(figures.planner_model_ms);
      if (complete) round_after_plan_ms.push_back(figures.after_plan_ms);
    }
    if (complete) {
      round_moving_percent.push_back(figures.moving_cpu.percent);
      for (const auto& [kind, percent] : figures.moving_cpu.percent_by_kind) moving_by_kind[kind] += percent;
    }
    round_cpu_ms.push_back(figures.cpu.seconds * 1000.0);
    round_cpu_percent.push_back(figures.cpu.percent);
    round_window_s.push_back(figures.window_s);
    for (const auto& [kind, percent] : figures.cpu.percent_by_kind) cpu_by_kind[kind] += percent;
    auto append = [](std::vector<double>& to, const std::vector<double>& from) { to.insert(to.end(), from.begin(), from.end()); };
    append(in_progress_ms, figures.in_progress_ms);
    append(goal_ms, figures.goal_ms);
    append(assigned_ms, figures.assigned_ms);
    append(reaction_ms, figures.reaction_ms);
    per_round.push_back({{"robots_in_progress", figures.robots_in_progress()},
                         {"all_in_progress_ms", complete ? figures.all_in_progress_ms() : -1.0},
                         {"plan_ms", figures.plan_ms},
                         {"after_plan_all_in_progress_ms", complete ? figures.after_plan_ms : -1.0},
                         {"cpu_ms", figures.cpu.seconds * 1000.0},
                         {"cpu_percent_of_one_core", figures.cpu.percent},
                         {"moving_cpu_percent_of_one_core", complete ? figures.moving_cpu.percent : -1.0}});
  }
  // Sums over the rounds above, means from here on.
  for (auto& [kind, percent] : cpu_by_kind) percent /= static_cast<double>(std::max<size_t>(1, measured_rounds.size()));
  for (auto& [kind, percent] : moving_by_kind) percent /= static_cast<double>(std::max<size_t>(1, round_moving_percent.size()));
  const bench::Summary rounds_moving = bench::summarize(round_moving_percent);
  const bench::Summary rounds_all = bench::summarize(round_all_ms), rounds_plan = bench::summarize(round_plan_ms),
                       rounds_model = bench::summarize(round_model_ms),
                       rounds_after = bench::summarize(round_after_plan_ms), rounds_cpu = bench::summarize(round_cpu_ms),
                       rounds_cpu_percent = bench::summarize(round_cpu_percent),
                       rounds_window = bench::summarize(round_window_s), progress = bench::summarize(in_progress_ms),
                       first_goals = bench::summarize(goal_ms), assigned = bench::summarize(assigned_ms),
                       agent_reaction = bench::summarize(reaction_ms);
  const size_t fewest_in_progress =
      measured_rounds.empty() ? 0
                              : std::min_element(measured_rounds.begin(), measured_rounds.end(),
                                                 [](const RoundFigures& a, const RoundFigures& b) {
                                                   return a.robots_in_progress() < b.robots_in_progress();
                                                 })->robots_in_progress();
  json result = {{"benchmark", "scale"},
                 {"machine", bench::to_json(machine)},
                 {"robots", robots},
                 {"processes", group.children().size()},
                 {"discovery_server", discovery_server},
                 {"lease_ms", lease_ms != 0 ? lease_ms : static_cast<int>(options.lease.count())},
                 {"robot_nice", robot_nice},
                 {"spawn_ms", spawn_ms},
                 {"discovery",
                  {{"task_manager_sees_all_ms", tm_sees_all_ms},
                   {"task_manager_gave_up_waiting", !tm_missing.empty()},
                   {"all_ready_ms", all_ready_ms}}},
                 {"idle", {{"window_s", idle_window_s}, {"cpu_percent_of_one_core", idle_cpu.percent}, {"cpu_percent_by_kind", idle_cpu.percent_by_kind}}},
                 {"rss_mb", {{"agent", bench::to_json(agents)}, {"driver", bench::to_json(drivers)}, {"services", services_rss}}},
                 // Every robot driving its hop (after the dispatch, until all ended it).
                 {"moving", {{"cpu_percent_of_one_core", bench::to_json(rounds_moving)}, {"cpu_percent_by_kind", moving_by_kind}}},
                 {"dispatch_to_all",
                  {{"rounds", rounds},
                   {"rounds_measured", measured_rounds.size()},
                   {"robots_in_progress", fewest_in_progress},
                   {"all_in_progress", all_in_progress},
                   // p50 over the rounds of each round's last IN_PROGRESS
                   {"all_in_progress_ms", all_in_progress ? rounds_all.p50 : -1.0},
                   {"all_in_progress_ms_over_rounds", bench::to_json(rounds_all)},
                   {"in_progress_ms", bench::to_json(progress)},
                   {"first_driver_goal_ms", bench::to_json(first_goals)},
                   {"assignment_seen_ms", bench::to_json(assigned)},
                   {"assignment_to_in_progress_ms", bench::to_json(agent_reaction)},
                   {"window_s", rounds_window.p50},
                   {"cpu_percent_of_one_core", rounds_cpu_percent.p50},
                   {"cpu_percent_by_kind", cpu_by_kind},
                   {"cpu_ms", rounds_cpu.p50},
                   {"cpu_ms_over_rounds", bench::to_json(rounds_cpu)},
                   {"plan_ms", rounds_plan.n > 0 ? rounds_plan.p50 : -1.0},
                   {"planner_model_ms", rounds_model.n > 0 ? rounds_model.p50 : -1.0},
                   {"after_plan_all_in_progress_ms", all_in_progress && rounds_after.n > 0 ? rounds_after.p50 : -1.0},
                   {"per_round", per_round},
                   {"answer", measured_rounds.empty() ? "" : measured_rounds.front().answer}}},
                 {"targets_at_100",
                  {{"discovery_s", 10}, {"dispatch_to_all_ms", 200}, {"rss_per_agent_mb", 25}, {"idle_cpu_percent", 5}}}};
  if (!tm_missing.empty()) result["discovery"]["task_manager_message"] = tm_missing;

  // The same figure for bare DDS with as many processes, and the ratio.
  const double dispatch_cpu_ms = rounds_cpu.p50;
  if (baseline) {
    result["dds_baseline"] = {{"processes", baseline->processes},
                              {"spawn_ms", baseline->spawn_ms},
                              {"all_answered_ms", baseline->all_answered_ms},
                              {"idle", {{"window_s", baseline->idle_window_s}, {"cpu_percent_of_one_core", baseline->idle_cpu_percent}}},
                              {"rss_mb", bench::to_json(baseline->rss_mb)},
                              {"dispatch_to_all_ms", bench::to_json(baseline->dispatch_ms)},
                              {"dispatch_cpu_ms", baseline->dispatch_cpu_ms}};
    auto ratio = [](double ours, double dds) { return dds > 0.0 && ours >= 0.0 ? ours / dds : -1.0; };
    result["vs_dds"] = {{"discovery", ratio(tm_sees_all_ms, baseline->all_answered_ms)},
                        {"dispatch_to_all", ratio(all_in_progress ? rounds_all.p50 : -1.0, baseline->dispatch_ms.p50)},
                        {"dispatch_cpu", ratio(dispatch_cpu_ms, baseline->dispatch_cpu_ms)},
                        {"idle_cpu", ratio(idle_cpu.percent, baseline->idle_cpu_percent)}};
  }
  auto dds_cell = [&](const std::function<std::string(const DdsBaseline&)>& cell) {
    return baseline ? cell(*baseline) : std::string("-");
  };
  bench::Table table({"measure", "value", "raw DDS, same processes", "target (N=100)"});
  table.add({"processes", std::to_string(group.children().size()),
             dds_cell([](const DdsBaseline& b) { return std::to_string(b.processes) + " peers"; }), "-"});
  table.add({"task manager sees all N", bench::fixed(tm_sees_all_ms / 1000.0, 2) + " s" + (tm_missing.empty() ? "" : " (gave up)"),
             dds_cell([](const DdsBaseline& b) { return bench::fixed(b.all_answered_ms / 1000.0, 2) + " s, all peers answer"; }),
             "< 10 s"});
  table.add({"  of which spawning", bench::fixed(spawn_ms / 1000.0, 2) + " s",
             dds_cell([](const DdsBaseline& b) { return bench::fixed(b.spawn_ms / 1000.0, 2) + " s"; }), "-"});
  table.add({"all services + robots ready", bench::fixed(all_ready_ms / 1000.0, 2) + " s", "-", "-"});
  const std::string rounds_note = " (p50 of " + std::to_string(rounds_all.n) + " rounds, " +
                                  bench::fixed(rounds_all.min, 0) + "-" + bench::fixed(rounds_all.max, 0) + ")";
  table.add({"dispatch to all IN_PROGRESS",
             all_in_progress ? bench::fixed(rounds_all.p50, 1) + " ms" + rounds_note
                             : std::to_string(fewest_in_progress) + "/" + std::to_string(robots) + " robots in a round",
             dds_cell([](const DdsBaseline& b) {
               return bench::fixed(b.dispatch_ms.p50, 1) + " ms (p50 of " + std::to_string(b.dispatch_ms.n) + ", max " +
                      bench::fixed(b.dispatch_ms.max, 1) + ")";
             }),
             "< 200 ms"});
  if (measured_rounds.size() > 1 && measured_rounds.front().robots_in_progress() == static_cast<size_t>(robots)) {
    // The first command after start-up also pays for first use (the
    // gateway's and task manager's first plan, lazily bound code): shown apart.
    table.add({"  first round", bench::fixed(measured_rounds.front().all_in_progress_ms(), 1) + " ms", "-", "-"});
  }
  table.add({"  median robot IN_PROGRESS", bench::fixed(progress.p50, 1) + " ms", "-", "-"});
  table.add({"  of which the plan (model)", bench::fixed(rounds_plan.p50, 1) + " ms (" + bench::fixed(rounds_model.p50, 1) + " ms)", "-", "-"});
  table.add({"  after the plan, all IN_PROGRESS", all_in_progress && rounds_after.n > 0 ? bench::fixed(rounds_after.p50, 1) + " ms" : "-", "-", "-"});
  table.add({"  assignments seen p50/max", bench::fixed(assigned.p50, 1) + " / " + bench::fixed(assigned.max, 1) + " ms", "-", "-"});
  table.add({"  assignment -> IN_PROGRESS p50/max", bench::fixed(agent_reaction.p50, 1) + " / " + bench::fixed(agent_reaction.max, 1) + " ms", "-", "-"});
  table.add({"  CPU meanwhile", bench::fixed(rounds_cpu_percent.p50, 0) + " % of one core, " + bench::fixed(dispatch_cpu_ms, 0) + " ms",
             dds_cell([](const DdsBaseline& b) { return bench::fixed(b.dispatch_cpu_ms, 0) + " ms per round"; }), "-"});
  for (const auto& [kind, percent] : cpu_by_kind) {
    if (percent >= 1.0) table.add({"    " + kind, bench::fixed(percent, 0) + " %", "-", "-"});
  }
  table.add({"  first driver goal p50/max", bench::fixed(first_goals.p50, 1) + " / " + bench::fixed(first_goals.max, 1) + " ms", "-", "-"});
  table.add({"RSS per agent p50/max", bench::fixed(agents.p50, 1) + " / " + bench::fixed(agents.max, 1) + " MB",
             dds_cell([](const DdsBaseline& b) { return bench::fixed(b.rss_mb.p50, 1) + " / " + bench::fixed(b.rss_mb.max, 1) + " MB per peer"; }),
             "< 25 MB"});
  table.add({"RSS per driver p50/max", bench::fixed(drivers.p50, 1) + " / " + bench::fixed(drivers.max, 1) + " MB", "-", "-"});
  table.add({"idle CPU, whole system", bench::fixed(idle_cpu.percent, 1) + " % of one core",
             dds_cell([](const DdsBaseline& b) { return bench::fixed(b.idle_cpu_percent, 1) + " %"; }), "< 5 %"});
  for (const auto& [kind, percent] : idle_cpu.percent_by_kind) table.add({"  idle CPU " + kind, bench::fixed(percent, 1) + " %", "-", "-"});
  if (rounds_moving.n > 0) {
    table.add({"CPU while every robot drives", bench::fixed(rounds_moving.p50, 1) + " % of one core (p50 of " +
                                                   std::to_string(rounds_moving.n) + " rounds)", "-", "-"});
    for (const auto& [kind, percent] : moving_by_kind) {
      if (percent >= 1.0) table.add({"  " + kind, bench::fixed(percent, 1) + " %", "-", "-"});
    }
  }
  const std::string discovery = std::string(discovery_server ? "discovery server" : "multicast discovery") + ", lease " +
                                std::to_string(options.lease.count()) + " ms";
  const std::string out = "scale, " + std::to_string(robots) + " robots, builtin model, " + discovery +
                          (robot_nice != 0 ? ", robots at nice " + std::to_string(robot_nice) : "") + "; " +
                          bench::describe(machine) + "\n" + table.render();
  return emit_result("scale", result, out, args->get("json"));
}

const bool registered = register_benchmark(
    "scale", {kUsage, "N agents + N drivers as processes: discovery, dispatch to all, RSS, idle CPU", bench_scale});

}  // namespace
}  // namespace comuros::cli
