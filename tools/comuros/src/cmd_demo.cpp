#include "command.h"
#include "cmd_demo_ui.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "comuros/clock.h"
#include "comuros/dds/names.h"
#include "comuros/dds/request_reply.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/env.h"
#include "comuros/ids.h"
#include "comuros/service/args.h"
#include "mission_observer.h"
#include "system_launcher.h"
#include "terminal_chat.h"

namespace comuros::cli {

using nlohmann::json;
using namespace std::chrono_literals;

namespace {

std::atomic<bool> interrupted{false};
void on_signal(int) { interrupted = true; }

// Waits (polling) until `done` or the deadline or Ctrl-C; returns done().
bool wait_until(const std::function<bool()>& done, std::chrono::steady_clock::time_point deadline) {
  while (!done()) {
    if (interrupted || std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

// The simulated person of a demo: once a human step waits, they do what the
// scenario says in the world (there is no robot to do it), then report done.
Status perform_human_help(const scenario::DemoStep& step, MissionObserver& observer, dds::Participant& participant,
                          dds::Writer<UserCommand>& commands, std::chrono::steady_clock::time_point deadline,
                          double time_scale) {
  std::string step_id;
  const bool waiting = wait_until([&] {
    const auto plan = observer.plan();
    if (!plan) return false;
    for (const PlanStep& s : plan->steps()) {
      if (s.kind() == STEP_HUMAN && s.state() == TASK_IN_PROGRESS) {
        step_id = s.id();
        return true;
      }
    }
    return false;
  }, deadline);
  if (!waiting) return make_error(ErrorCode::kTimeout, "no human step was asked for in time");
  // The person takes a while (delay_s simulated seconds) to come and do it.
  if (step.delay_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(step.delay_s / time_scale));
  dds::Requester<WorldCommand, WorldReply> world(participant, topics::kWorldCommand, topics::kWorldReply, "demo/human");
  if (!world.wait_for_service(5s)) return make_error(ErrorCode::kUnavailable, "the world simulation does not answer");
  WorldCommand act;
  act.robot("human");
  act.op(WORLD_PLACE_ON);
  act.object(step.puts_object);
  act.target(step.puts_on);
  auto reply = world.call(act, 10s);
  if (!reply) return make_error(reply.error().code, "the person's action: " + reply.error().message);
  if (!reply->ok()) return make_error(ErrorCode::kFailed, "the person could not put " + step.puts_object + " on " + step.puts_on + ": " + reply->error());
  UserCommand done;
  done.id(unique_id("human"));
  done.kind(COMMAND_HUMAN_DONE);
  done.source("human");
  done.text(step.human);
  done.ref(step_id);
  done.stamp(wall_now_s());
  return commands.write(done);
}

struct Outcome {
  bool completed = false;
  std::string reason;
};

void print_status(const char* text) { std::fprintf(stderr, "comuros demo: %s\n", text); }

}  // namespace

namespace {

int demo_command(int argc, char** argv) {
  auto args = service::Args::parse(argc, argv, {"scenario", "variant", "report", "llm", "llm-config", "timeout", "logs", "no-color!", "ui!", "ui-port"}, 2);
  if (!args) {
    std::fprintf(stderr, "comuros demo: %s\n", args.error().message.c_str());
    return 2;
  }
  const std::string scenario_spec =
      args->get("scenario", "hardware_experiment") + (args->has("variant") ? "#" + args->get("variant") : "");
  auto scenario = scenario::load(scenario_spec);
  if (!scenario) {
    std::fprintf(stderr, "comuros demo: %s\n", scenario.error().message.c_str());
    return 2;
  }
  double timeout_s = scenario->demo_timeout_s;
  if (args->has("timeout")) {
    try {
      timeout_s = std::stod(args->get("timeout"));
    } catch (const std::exception&) {
      std::fprintf(stderr, "comuros demo: --timeout '%s' is not a number of seconds\n", args->get("timeout").c_str());
      return 2;
    }
  }
  int ui_port = 8765;
  if (args->has("ui-port")) {
    try {
      size_t used = 0;
      ui_port = std::stoi(args->get("ui-port"), &used);
      if (used != args->get("ui-port").size() || ui_port < 0 || ui_port > 65535) throw std::out_of_range("port");
    } catch (const std::exception&) {
      std::fprintf(stderr, "comuros demo: --ui-port '%s' is not a port number (0-65535; 0 = any)\n",
                   args->get("ui-port").c_str());
      return 2;
    }
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  // One system per demo run: its own partition unless the caller chose one.
  const OwnSystem own = own_system("comuros-demo", "demo", *scenario);
  const dds::ParticipantOptions& participant_options = own.participant;
  const double time_scale = own.time_scale;
  SystemOptions system;
  system.scenario_spec = scenario_spec;
  system.llm_spec = args->get("llm", "");
  // The children run in their own directories' context: the file must be found from anywhere.
  if (args->has("llm-config")) system.llm_config = std::filesystem::absolute(args->get("llm-config")).string();
  system.env = own.env;
  const std::string log_dir = args->get("logs", "/tmp/comuros-demo-" + std::to_string(getpid()));

  const double epoch = wall_now_s();
  std::fprintf(stderr, "comuros demo: %s on COMUROS_DOMAIN=%d COMUROS_PARTITION=%s, logs in %s\n", scenario->name.c_str(),
               participant_options.domain_id, participant_options.partition.c_str(), log_dir.c_str());
  const bool color = !args->has("no-color") && isatty(STDOUT_FILENO) != 0;
  TerminalChat terminal(stdout, color, epoch);
  // The demo's own DDS entities go before the system stops (below): Fast DDS
  // 2.9.1 can abort in its lease check while every other participant leaves
  // at once (PDP::check_remote_participant_liveliness, docs/dds.md).
  struct DemoLink {
    dds::Participant participant;
    MissionObserver observer;
    dds::Writer<UserCommand> commands;
    dds::Writer<RawEvent> raw_events;
    DemoLink(const dds::ParticipantOptions& options, TerminalChat& terminal)
        : participant(options),
          observer(participant, [&terminal](const ChatMessage& m) { terminal.print(m); }),
          commands(participant, topics::kUserCommand),
          raw_events(participant, topics::kRawEvent) {}
  };
  auto link = std::make_unique<DemoLink>(participant_options, terminal);
  dds::Participant& participant = link->participant;
  MissionObserver& observer = link->observer;
  dds::Writer<UserCommand>& commands = link->commands;
  dds::Writer<RawEvent>& raw_events = link->raw_events;

  Outcome outcome;
  process::ProcessGroup group(log_dir);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(timeout_s));
  if (Status started = start_system(group, *scenario, system); !started) {
    outcome.reason = started.error().message;
  } else {
    if (args->has("ui")) {
      // The web interface is one more child: it stops with the rest.
      auto url = start_web_ui(group, system.env, ui_port, 15s);
      if (url) std::fprintf(stderr, "comuros demo: web interface at %s\n", url->c_str());
      else outcome.reason = url.error().message;
    }
    const Status up = outcome.reason.empty()
                          ? wait_until_ready(group, observer, *scenario, 30s, [] { return !interrupted.load(); })
                          : Status(make_error(ErrorCode::kFailed, outcome.reason));
    const bool ready = up.has_value();
    if (!ready) outcome.reason = up.error().message;
    for (size_t i = 0; ready && outcome.reason.empty() && i < scenario->demo_steps.size(); ++i) {
      const scenario::DemoStep& step = scenario->demo_steps[i];
      if (!step.after_robot.empty()) {
        // An interruption "mid-way": wait until the robot is at that part of the work.
        const bool reached = wait_until([&] {
          const auto plan = observer.plan();
          if (!plan) return false;
          for (const PlanStep& s : plan->steps()) {
            const bool assigned = std::find(s.assignees().begin(), s.assignees().end(), step.after_robot) != s.assignees().end();
            if (assigned && s.state() == TASK_IN_PROGRESS && s.task().find(step.after_task) != std::string::npos) return true;
          }
          return false;
        }, deadline);
        if (!reached) {
          outcome.reason = "demo step " + std::to_string(i + 1) + ": " + step.after_robot + " never started a step with '" +
                           step.after_task + "'";
          break;
        }
      }
      if (step.delay_s > 0.0 && step.human.empty()) {
        std::this_thread::sleep_for(std::chrono::duration<double>(step.delay_s / time_scale));
      }
      if (!step.human.empty()) {
        if (Status helped = perform_human_help(step, observer, participant, commands, deadline, time_scale);
            !helped) {
          outcome.reason = "demo step " + std::to_string(i + 1) + ": " + helped.error().message;
          break;
        }
        continue;
      }
      if (!step.event.empty()) {
        RawEvent event;
        event.id(unique_id("demo-event"));
        event.source(step.source);
        event.text(step.event);
        event.stamp(wall_now_s());
        (void)raw_events.wait_for_readers(1, 5s);  // a volatile event before the classifier matched is lost
        if (Status written = raw_events.write(event); !written) {
          outcome.reason = written.error().message;
          break;
        }
        continue;
      }
      UserCommand command;
      command.id(unique_id("user"));
      command.kind(COMMAND_SAY);
      command.source("user");
      command.text(step.say);
      command.stamp(wall_now_s());
      if (Status written = commands.write(command); !written) {
        outcome.reason = written.error().message;
        break;
      }
      if (step.wait_for.empty()) continue;
      const bool want_done = step.wait_for == "goal_completed";
      std::string failure;
      const bool reached = wait_until([&] {
        if (const auto refused = observer.planning_failure()) {
          failure = "the task manager could not plan: " + refused->text;
          return true;
        }
        const auto goals = observer.goals_of(command.id());
        if (goals.empty()) return false;
        for (const PlanGoal& goal : goals) {
          if (goal.state() == TASK_FAILED) {
            failure = "goal '" + goal.text() + "' failed: " + (goal.reason().empty() ? "see chat" : goal.reason());
            return true;
          }
          const bool started_or_done = goal.state() == TASK_IN_PROGRESS || goal.state() == TASK_COMPLETED;
          if (want_done ? goal.state() != TASK_COMPLETED : !started_or_done) return false;
        }
        return true;
      }, deadline);
      if (!failure.empty()) outcome.reason = failure;
      else if (!reached) outcome.reason = "'" + step.say + "' did not reach " + step.wait_for + " in time";
    }
    if (outcome.reason.empty() && !interrupted) {
      std::string failure;
      const bool finished = wait_until([&] {
        if (const auto refused = observer.planning_failure()) {
          failure = "the task manager could not plan: " + refused->text;
          return true;
        }
        const auto plan = observer.plan();
        if (!plan || plan->goals().empty()) return false;
        for (const PlanGoal& goal : plan->goals()) {
          if (goal.state() == TASK_FAILED) {
            failure = "goal " + goal.id() + " failed";
            return true;
          }
          // A goal the user withdrew is finished too.
          if (goal.state() != TASK_COMPLETED && goal.state() != TASK_CANCELLED) return false;
        }
        return observer.failed_checks(*scenario).empty();
      }, deadline);
      if (!failure.empty()) outcome.reason = failure;
      else if (finished) outcome.completed = true;
      else if (interrupted) outcome.reason = "interrupted";
      else {
        outcome.reason = "not completed within " + std::to_string(static_cast<int>(timeout_s)) + " s";
        for (const std::string& check : observer.failed_checks(*scenario)) outcome.reason += "; " + check;
      }
    }
    if (interrupted && outcome.reason.empty()) outcome.reason = "interrupted";
  }
  std::this_thread::sleep_for(200ms);  // let the last chat messages arrive

  json report;
  report["scenario"] = scenario->name;
  report["completed"] = outcome.completed;
  report["reason"] = outcome.reason;
  report["duration_s"] = wall_now_s() - epoch;
  report["chat"] = json::array();
  for (const ChatRecord& record : observer.chat()) {
    report["chat"].push_back({{"t", record.stamp - epoch}, {"role", record.role}, {"source", record.source},
                              {"text", record.text}});
  }
  report["tasks"] = json::array();
  report["goals"] = json::array();
  if (const auto plan = observer.plan()) {
    for (const PlanStep& step : plan->steps()) {
      report["tasks"].push_back({{"id", step.id()}, {"assignees", step.assignees()}, {"task", step.task()},
                                 {"status", to_string(step.state())}, {"goal", step.goal()},
                                 {"kind", to_string(step.kind())},
                                 {"depends_on", step.depends_on()}, {"detail", step.detail()}});
    }
    for (const PlanGoal& goal : plan->goals()) {
      report["goals"].push_back({{"id", goal.id()}, {"text", goal.text()}, {"assignees", goal.assignees()},
                                 {"classification", goal.classification()},
                                 {"classifications", observer.classifications_of(goal.id())},
                                 {"status", to_string(goal.state())}});
    }
  }
  report["processes"] = json::array();
  for (const process::Child& child : group.children()) {
    report["processes"].push_back({{"name", child.name}, {"pid", child.pid}, {"log", child.log.string()}});
  }
  const bool interrupted_in_mission = interrupted.load();
  if (args->has("ui") && !interrupted) {
    print_status("the mission is over; the web interface stays open until Ctrl-C");
    while (!interrupted) std::this_thread::sleep_for(100ms);
  }
  link.reset();
  group.stop();
  if (args->has("report")) {
    std::ofstream out(args->get("report"));
    out << report.dump(2) << "\n";
    if (!out) std::fprintf(stderr, "comuros demo: cannot write report %s\n", args->get("report").c_str());
  }
  if (outcome.completed) {
    print_status("mission completed");
    return 0;
  }
  std::fprintf(stderr, "comuros demo: mission NOT completed: %s (logs in %s)\n", outcome.reason.c_str(), log_dir.c_str());
  return interrupted_in_mission ? 130 : 1;
}

}  // namespace

const bool registered = register_command(
    "demo", {"demo [--scenario NAME|DIR|FILE] [--variant NAME] [--report FILE] [--llm SPEC] [--llm-config FILE] [--timeout S] [--logs DIR] [--no-color] "
             "[--ui [--ui-port N]]",
             "start the whole system for a scenario, play its script, print the chat; exit 0 only if the mission "
             "completed; --variant applies one of the scenario's variants; --ui also serves the web interface (prints its URL) and keeps it open until Ctrl-C",
             demo_command});

}  // namespace comuros::cli
