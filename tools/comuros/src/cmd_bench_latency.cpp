// `comuros bench latency`: what the system adds between a user's command (or
// a driver's raw event) and the first goal at a driver, with an instant model
// (the builtin planner), next to the raw DDS round trip between two
// processes with the same QoS (bench_round_trip.h). The whole system runs as
// separate processes (system_launcher.h); this process plays the user and a
// driver's sensor and listens on the driver topics.
//
// Hops on the critical path (each one DDS write -> read between processes):
//  command: user_command, llm request + reply (planner), task_assignment,
//           llm request + reply (robot_code), driver goal                  = 7
//  event:   (from the raw event's arrival) llm request + reply (classifier),
//           classified event, llm request + reply (planner), task_assignment,
//           driver cancel                                                  = 7
//           (the replan's first step stops the robot: its driver message is
//           the cancel; the first driver *goal* of the replan comes after the
//           stop is reported done, and is measured too)
// The event is the paper's: the green object falls off the quadruped (the
// world sim's scripted disruption) and burger's camera driver reports it.
// That happens once per mission, so each event run starts a fresh system.
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>

#include "bench_processes.h"
#include "bench_registry.h"
#include "bench_round_trip.h"
#include "comuros/bench/machine.h"
#include "comuros/bench/stats.h"
#include "comuros/bench/table.h"
#include "comuros/clock.h"
#include "comuros/dds/driver_topic_readers.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/writer.h"
#include "comuros/ids.h"
#include "comuros/service/args.h"
#include "comuros/task_manager/journal.h"
#include "mission_observer.h"
#include "system_launcher.h"

namespace comuros::cli {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr const char* kUsage =
    "[--runs N] [--event-runs N] [--pings N] [--time-scale X] [--journal-sync before-effects|every-record|none] [--logs DIR] "
    "[--json FILE|-]";
constexpr int kCommandHops = 7;
constexpr int kEventHops = 7;

int usage_error(const std::string& message) { return bench_usage_error("latency", kUsage, message); }

int fail(const std::string& message, const process::ProcessGroup& group) {
  return bench_failure("latency", message, group.log_dir().string());
}


// What arrived on the driver and task topics, with arrival times; waits are
// woken by the readers (no polling).
class DriverTraffic {
 public:
  struct Arrival {
    Clock::time_point at;
    std::string robot;
  };

  DriverTraffic(dds::Participant& participant, const std::vector<std::string>& robots)
      : goals_(participant, robots, &topics::DriverTopics::goal,
               [this](const DriverGoal& goal) { add(goal_arrivals_, goal.robot()); }),
        cancels_(participant, robots, &topics::DriverTopics::cancel,
                 [this](const DriverCancel& cancel) { add(cancel_arrivals_, cancel.robot()); }),
        statuses_(participant, topics::kTaskStatus, [this](const TaskStatus& status) {
          if (status.state() == TASK_COMPLETED) add(completions_, status.robot());
        }),
        raw_events_(participant, topics::kRawEvent, [this](const RawEvent& event) { add(raw_event_arrivals_, event.source()); }),
        llm_requests_(participant, topics::kLlmRequest,
                      [this](const LlmRequest& request) {
                        {
                          std::lock_guard<std::mutex> lock(mutex_);
                          route_of_[request.header().request_id()] = request.route();
                        }
                        add_stage("llm request " + request.route());
                      }),
        llm_replies_(participant, topics::kLlmReply,
                     [this](const LlmReply& reply) {
                       std::string route;
                       {
                         std::lock_guard<std::mutex> lock(mutex_);
                         const auto found = route_of_.find(reply.header().request_id());
                         route = found == route_of_.end() ? "?" : found->second;
                       }
                       add_stage("llm reply " + route);
                     }),
        assignments_(participant, topics::kTaskAssignment,
                     [this](const TaskAssignment&) { add_stage("task assignment"); }) {}

  // When each intermediate sample of the command path (`stages`, in order)
  // first arrived here after `since`; a stage not seen ends the list.
  std::vector<Clock::time_point> stage_arrivals(const std::vector<std::string>& stages, Clock::time_point since) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Clock::time_point> found;
    Clock::time_point after = since;
    for (const std::string& stage : stages) {
      const auto at = first_after(stage_arrivals_, stage, after);
      if (!at) break;
      found.push_back(*at);
      after = *at;
    }
    return found;
  }

  // The first raw event (from any source) that arrived after `since`.
  std::optional<Clock::time_point> wait_raw_event(Clock::time_point since, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    std::optional<Clock::time_point> found;
    changed_.wait_for(lock, timeout, [&] { return (found = first_after(raw_event_arrivals_, "", since)).has_value(); });
    return found;
  }

  // The first goal (or cancel, with `or_cancel`) for `robot` ("" = any) that arrived after `since`.
  std::optional<Clock::time_point> wait_goal(const std::string& robot, Clock::time_point since, bool or_cancel,
                                             std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    std::optional<Clock::time_point> found;
    changed_.wait_for(lock, timeout, [&] {
      found = first_after(goal_arrivals_, robot, since);
      if (or_cancel) {
        const auto cancel = first_after(cancel_arrivals_, robot, since);
        if (cancel && (!found || *cancel < *found)) found = cancel;
      }
      return found.has_value();
    });
    return found;
  }

  bool wait_completed(const std::string& robot, Clock::time_point since, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return first_after(completions_, robot, since).has_value(); });
  }

 private:
  void add(std::vector<Arrival>& list, const std::string& robot) {
    const auto now = Clock::now();
    std::lock_guard<std::mutex> lock(mutex_);
    list.push_back({now, robot});
    changed_.notify_all();
  }
  void add_stage(const std::string& stage) { add(stage_arrivals_, stage); }
  static std::optional<Clock::time_point> first_after(const std::vector<Arrival>& list, const std::string& robot,
                                                      Clock::time_point since) {
    for (const Arrival& arrival : list) {
      if ((robot.empty() || arrival.robot == robot) && arrival.at > since) return arrival.at;
    }
    return std::nullopt;
  }

  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<Arrival> goal_arrivals_, cancel_arrivals_, completions_, raw_event_arrivals_;
  std::vector<Arrival> stage_arrivals_;  // `robot` holds the stage's name
  std::map<std::string, std::string> route_of_;  // llm request id -> route
  dds::DriverTopicReaders<DriverGoal> goals_;
  dds::DriverTopicReaders<DriverCancel> cancels_;
  dds::Reader<TaskStatus> statuses_;
  dds::Reader<RawEvent> raw_events_;
  dds::Reader<LlmRequest> llm_requests_;
  dds::Reader<LlmReply> llm_replies_;
  dds::Reader<TaskAssignment> assignments_;
};

// The command path's stages as seen from the bench (each arrival is also
// when the next process got the sample, give or take the bench's own reader
// thread): the time between two arrivals is the previous process's work
// plus one hop.
const std::vector<std::string> kCommandStages = {"llm request planner", "llm reply planner", "task assignment",
                                                 "llm request robot_code", "llm reply robot_code"};
const std::vector<std::string> kCommandStageNames = {
    "task manager: command -> planner request", "gateway: planner request -> reply",
    "task manager: planner reply -> assignment", "agent: assignment -> robot_code request",
    "gateway: robot_code request -> reply", "agent: robot_code reply -> driver goal"};

std::string verdict(const json& ratio) {
  if (!ratio["p50"].is_number()) return "not measured";
  return ratio["p50"].get<double>() <= 3.0 ? "met" : "MISSED";
}

json ratio_json(const bench::Summary& pipeline, int hops, const bench::Summary& hop) {
  if (pipeline.n == 0) return {{"hops", hops}, {"p50", nullptr}, {"p99", nullptr}};
  return {{"hops", hops},
          {"p50", pipeline.p50 / (hops * hop.p50)},
          {"p99", pipeline.p99 / (hops * hop.p99)}};
}

int bench_latency(int argc, char** argv) {
  auto args = service::Args::parse(argc, argv, {"runs", "event-runs", "pings", "time-scale", "journal-sync", "logs", "json"}, 3);
  if (!args) return usage_error(args.error().message);
  auto runs = integer_option(*args, "runs", 200, 1, 100000);
  if (!runs) return usage_error(runs.error().message);
  // Each event run starts a whole system (a few seconds): fewer by default.
  auto event_runs = integer_option(*args, "event-runs", 20, 0, 100000);
  if (!event_runs) return usage_error(event_runs.error().message);
  auto pings = integer_option(*args, "pings", 1000, 10, 1000000);
  if (!pings) return usage_error(pings.error().message);
  double time_scale = 10.0;
  try {
    time_scale = std::stod(args->get("time-scale", "10"));
  } catch (const std::exception&) {
    return usage_error("--time-scale: a number (simulated time speed-up), got '" + args->get("time-scale") + "'");
  }
  // The task manager's journal durability (its default: before-effects).
  const std::string journal_sync = args->get("journal-sync", "before-effects");
  if (auto parsed = task_manager::parse_journal_sync(journal_sync); !parsed) {
    return usage_error("--journal-sync: " + parsed.error().message);
  }
  const bench::MachineInfo machine = bench::machine_info();
  auto scenario = scenario::load("hardware_experiment");
  if (!scenario) return usage_error(scenario.error().message);

  const dds::ParticipantOptions options = bench_participant_options("latency");
  auto env = bench_child_env(options);
  env["COMUROS_TIME_SCALE"] = std::to_string(time_scale);
  dds::Participant participant(options);
  MissionObserver observer(participant, {});
  DriverTraffic traffic(participant, scenario->robot_names());
  dds::Writer<UserCommand> commands(participant, topics::kUserCommand);
  dds::Writer<RawEvent> events(participant, topics::kRawEvent);
  process::ProcessGroup group(bench_log_dir("latency", args->get("logs")));

  auto trips = measure_round_trips(participant, group, env, *pings);
  if (!trips) return fail("raw DDS round trip: " + trips.error().message, group);
  std::vector<double> hops;
  for (const double trip : *trips) hops.push_back(trip / 2.0);

  SystemOptions system{"hardware_experiment", "builtin", env, "", {"--journal-sync", journal_sync}};
  if (Status started = start_system(group, *scenario, system); !started) return fail(started.error().message, group);
  if (Status ready = wait_until_ready(group, observer, *scenario, 60s, [] { return true; }); !ready) {
    return fail(ready.error().message, group);
  }
  if (!commands.wait_for_readers(1, 10s) || !events.wait_for_readers(1, 10s)) {
    return fail("the task manager / classifier did not match the bench's writers", group);
  }

  auto say = [&](const std::string& text) -> Status {
    UserCommand command;
    command.id(unique_id("bench"));
    command.kind(COMMAND_SAY);
    command.source("user");
    command.text(text);
    command.stamp(wall_now_s());
    return commands.write(command);
  };
  // Command path: waffle drives back and forth between two points 1 m apart.
  std::vector<double> command_ms;
  std::vector<std::vector<double>> stage_ms(kCommandStageNames.size());
  for (int i = 0; i < *runs; ++i) {
    const std::string text = i % 2 == 0 ? "waffle go to (1.6, 1.2)" : "waffle go to (0.6, 1.2)";
    const auto start = Clock::now();
    if (Status written = say(text); !written) return fail(written.error().message, group);
    auto goal = traffic.wait_goal("waffle", start, false, 20s);
    if (!goal) return fail("run " + std::to_string(i) + ": no driver goal for waffle within 20 s of '" + text + "'", group);
    command_ms.push_back(ms_between(start, *goal));
    std::vector<Clock::time_point> marks = traffic.stage_arrivals(kCommandStages, start);
    if (marks.size() == kCommandStages.size() && marks.back() <= *goal) {
      marks.insert(marks.begin(), start);
      marks.push_back(*goal);
      for (std::size_t k = 0; k + 1 < marks.size(); ++k) stage_ms[k].push_back(ms_between(marks[k], marks[k + 1]));
    }
    if (!traffic.wait_completed("waffle", *goal, 60s)) return fail("run " + std::to_string(i) + ": waffle did not complete '" + text + "'", group);
  }

  group.stop();

  // Event path: a fresh system per run (own partition, own logs); the demo's
  // two commands; the quadruped drops the object 1.5 m into its carry;
  // burger's driver reports it on comuros/event/raw.
  std::vector<double> event_first_ms, event_goal_ms;
  std::string event_error;
  for (int i = 0; i < *event_runs && event_error.empty(); ++i) {
    dds::ParticipantOptions run_options = options;
    run_options.partition = options.partition + "-event-" + std::to_string(i);
    auto run_env = env;
    run_env["COMUROS_PARTITION"] = run_options.partition;
    dds::Participant run_participant(run_options);
    MissionObserver run_observer(run_participant, {});
    DriverTraffic run_traffic(run_participant, scenario->robot_names());
    dds::Writer<UserCommand> run_commands(run_participant, topics::kUserCommand);
    process::ProcessGroup run_group(group.log_dir() / ("event-" + std::to_string(i)));
    const std::string where = "event run " + std::to_string(i) + ": ";
    const SystemOptions run_system{"hardware_experiment", "builtin", run_env, "", {"--journal-sync", journal_sync}};
    if (Status started = start_system(run_group, *scenario, run_system); !started) {
      event_error = where + started.error().message;
      break;
    }
    if (Status ready = wait_until_ready(run_group, run_observer, *scenario, 60s, [] { return true; }); !ready) {
      event_error = where + ready.error().message;
      break;
    }
    if (!run_commands.wait_for_readers(1, 10s)) {
      event_error = where + "the task manager did not match";
      break;
    }
    const auto start = Clock::now();
    for (const char* text : {"waffle go to the bottle", "robot_dog carry the green object on your back to (4, 0)"}) {
      UserCommand command;
      command.id(unique_id("bench"));
      command.kind(COMMAND_SAY);
      command.source("user");
      command.text(text);
      command.stamp(wall_now_s());
      if (Status written = run_commands.write(command); !written) event_error = where + written.error().message;
    }
    auto raw = run_traffic.wait_raw_event(start, 60s);
    if (!raw) {
      event_error = where + "no raw event within 60 s (the object did not fall, or burger did not see it; logs in " +
                    run_group.log_dir().string() + ")";
      break;
    }
    auto first = run_traffic.wait_goal("", *raw, true, 20s);
    auto replan_goal = run_traffic.wait_goal("", *raw, false, 20s);
    if (!first || !replan_goal) {
      event_error = where + "no replan reached a driver within 20 s of the raw event (logs in " + run_group.log_dir().string() + ")";
      break;
    }
    event_first_ms.push_back(ms_between(*raw, *first));
    event_goal_ms.push_back(ms_between(*raw, *replan_goal));
    run_group.stop();
  }

  const bench::Summary hop = bench::summarize(hops), rtt = bench::summarize(*trips), command = bench::summarize(command_ms),
                       event_first = bench::summarize(event_first_ms), event_goal = bench::summarize(event_goal_ms);
  const json command_ratio = ratio_json(command, kCommandHops, hop);
  const json event_ratio = ratio_json(event_first, kEventHops, hop);
  json result = {{"benchmark", "latency"},
                 {"machine", bench::to_json(machine)},
                 {"model", "builtin"},
                 {"time_scale", time_scale},
                 {"journal_sync", journal_sync},
                 {"dds_round_trip_ms", bench::to_json(rtt)},
                 {"dds_hop_ms", bench::to_json(hop)},
                 {"command_to_first_goal_ms", bench::to_json(command)},
                 {"command_ratio", command_ratio},
                 {"event_to_first_driver_command_ms", bench::to_json(event_first)},
                 {"event_to_first_goal_ms", bench::to_json(event_goal)},
                 {"event_ratio", event_ratio},
                 {"target_ratio_p50", 3.0}};
  if (!event_error.empty()) result["event_error"] = event_error;
  json breakdown = json::array();
  std::vector<bench::Summary> stage_summaries;
  for (std::size_t k = 0; k < kCommandStageNames.size(); ++k) {
    stage_summaries.push_back(bench::summarize(stage_ms[k]));
    breakdown.push_back({{"stage", kCommandStageNames[k]}, {"ms", bench::to_json(stage_summaries.back())}});
  }
  result["command_stages"] = breakdown;

  bench::Table table({"measure", "p50 ms", "p99 ms", "iqr ms", "n", "hops", "ratio p50", "ratio p99"});
  auto row = [&](const std::string& name, const bench::Summary& s, const json* ratio) {
    table.add({name, bench::fixed(s.p50, 3), bench::fixed(s.p99, 3), bench::fixed(s.iqr, 3), std::to_string(s.n),
               ratio ? std::to_string((*ratio)["hops"].get<int>()) : "-",
               ratio && (*ratio)["p50"].is_number() ? bench::fixed((*ratio)["p50"].get<double>(), 2) : "-",
               ratio && (*ratio)["p99"].is_number() ? bench::fixed((*ratio)["p99"].get<double>(), 2) : "-"});
  };
  row("raw DDS round trip", rtt, nullptr);
  row("raw DDS hop (rtt/2)", hop, nullptr);
  row("command -> first driver goal", command, &command_ratio);
  for (std::size_t k = 0; k < kCommandStageNames.size(); ++k) row("  " + kCommandStageNames[k], stage_summaries[k], nullptr);
  row("event -> first driver command", event_first, &event_ratio);
  row("event -> first driver goal", event_goal, nullptr);
  std::string text = "pipeline latency, builtin model, journal sync " + journal_sync + "; " + bench::describe(machine) + "\n" + table.render() +
                     "target: ratio at most 3 at p50: command " + verdict(command_ratio) + ", event " + verdict(event_ratio) + "\n";
  if (!event_error.empty()) text += "event path stopped early: " + event_error + "\n";
  const int code = emit_result("latency", result, text, args->get("json"));
  return code != 0 ? code : (event_error.empty() ? 0 : 1);
}

const bool registered = register_benchmark(
    "latency", {kUsage, "user command / raw event to the first driver goal, against the raw DDS hop", bench_latency});

}  // namespace
}  // namespace comuros::cli
