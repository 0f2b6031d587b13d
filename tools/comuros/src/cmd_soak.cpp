// `comuros soak`: the whole system of a scenario, started once, runs the
// mission loop for a given time while random faults hit it (processes killed
// and restarted, frozen, raw events injected); prints RSS per process over
// time and the stuck tasks; exit 1 on any stuck task or unfinished round.
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "comuros/clock.h"
#include "comuros/dds/names.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/env.h"
#include "comuros/ids.h"
#include "comuros/service/args.h"
#include "command.h"
#include "live_system.h"
#include "mission_observer.h"
#include "process_incarnations.h"
#include "soak_config.h"
#include "soak_disruptor.h"
#include "soak_report.h"
#include "stall_tracker.h"
#include "system_launcher.h"

namespace comuros::cli {

using namespace std::chrono_literals;

namespace {

std::atomic<bool> interrupted{false};
void on_signal(int) { interrupted = true; }

void complain(const std::string& message) { std::fprintf(stderr, "comuros soak: %s\n", message.c_str()); }

// Applies the command line over the file; false (printed) on a bad value.
bool apply_overrides(const service::Args& args, SoakConfig& config) {
  struct Override {
    const char* option;
    double* target;
    double scale;
  };
  double minutes = -1.0, seconds = -1.0;
  for (const Override& o : {Override{"minutes", &minutes, 1.0}, Override{"seconds", &seconds, 1.0},
                            Override{"disrupt-every", &config.disrupt_every_s, 1.0},
                            Override{"warmup-s", &config.warmup_s, 1.0},
                            Override{"sample-every-s", &config.sample_every_s, 1.0}}) {
    if (!args.has(o.option)) continue;
    if (!parse_seconds(args.get(o.option), (std::string("--") + o.option).c_str(), *o.target)) return false;
  }
  if (minutes >= 0.0 && seconds >= 0.0) {
    std::fprintf(stderr, "comuros soak: give --minutes or --seconds, not both\n");
    return false;
  }
  if (minutes >= 0.0) config.duration_s = minutes * 60.0;
  if (seconds >= 0.0) config.duration_s = seconds;
  if (config.sample_every_s <= 0.0) {
    std::fprintf(stderr, "comuros soak: --sample-every-s must be more than 0\n");
    return false;
  }
  if (args.has("seed")) {
    try {
      size_t used = 0;
      config.seed = std::stoull(args.get("seed"), &used);
      if (used != args.get("seed").size()) throw std::invalid_argument("seed");
    } catch (const std::exception&) {
      complain("--seed '" + args.get("seed") + "' is not a whole number");
      return false;
    }
  }
  return true;
}

// Goals created by `ids`, and whether all of them are finished / started.
struct RoundProgress {
  bool all_started = true;
  bool all_finished = true;
  std::string states;  // "goal g3 'text': IN_PROGRESS; ..."
};
RoundProgress progress_of(const MissionObserver& observer, const std::vector<std::string>& ids) {
  RoundProgress out;
  for (const std::string& id : ids) {
    const auto goals = observer.goals_of(id);
    if (goals.empty()) {
      out.all_started = out.all_finished = false;
      out.states += "command " + id + ": no goal yet; ";
      continue;
    }
    for (const PlanGoal& goal : goals) {
      const TaskState s = goal.state();
      const bool finished = s == TASK_COMPLETED || s == TASK_CANCELLED;
      out.all_finished = out.all_finished && finished;
      out.all_started = out.all_started && (finished || s == TASK_IN_PROGRESS);
      out.states += "goal " + goal.id() + " '" + goal.text() + "': " + to_string(s) + "; ";
    }
  }
  return out;
}

int soak_command(int argc, char** argv) {
  auto args = service::Args::parse(argc, argv,
                                   {"scenario", "config", "minutes", "seconds", "seed", "disrupt-every", "warmup-s",
                                    "sample-every-s", "json", "logs", "llm", "fail-on-growth!"},
                                   2);
  if (!args) {
    complain(args.error().message);
    return 2;
  }
  auto scenario = scenario::load(args->get("scenario", "hardware_experiment"));
  if (!scenario) {
    complain(scenario.error().message);
    return 2;
  }
  auto config = load_soak_config(args->has("config") ? std::filesystem::path(args->get("config"))
                                                     : scenario->directory / "soak.json");
  if (!config) {
    complain(config.error().message);
    return 2;
  }
  if (!apply_overrides(*args, *config)) return 2;
  const unsigned long long seed = config->seed != 0 ? config->seed : std::random_device{}();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  // One system per soak run, on its own partition unless the caller chose one (as `comuros demo`).
  const OwnSystem own = own_system("comuros-soak", "soak", *scenario);
  const dds::ParticipantOptions& participant_options = own.participant;
  SystemOptions system;
  system.scenario_spec = scenario->name;
  system.llm_spec = args->get("llm", "");
  system.env = own.env;
  system.task_manager_args = {"--watchdog", std::to_string(config->watchdog_s)};
  const std::filesystem::path log_dir = args->get("logs", "/tmp/comuros-soak-" + std::to_string(getpid()));
  std::fprintf(stderr,
               "comuros soak: %s for %.0f s, seed %llu, config %s, on COMUROS_DOMAIN=%d COMUROS_PARTITION=%s, logs in %s\n",
               scenario->name.c_str(), config->duration_s, seed, config->file.c_str(), participant_options.domain_id,
               participant_options.partition.c_str(), log_dir.c_str());

  dds::Participant participant(participant_options);
  MissionObserver observer(participant, {});
  dds::Writer<UserCommand> commands(participant, topics::kUserCommand);
  dds::Writer<RawEvent> raw_events(participant, topics::kRawEvent);
  process::ProcessGroup group(log_dir);
  ProcessIncarnations incarnations;
  StallTracker stalls(config->watchdog_s);
  const auto epoch = std::chrono::steady_clock::now();
  auto now_s = [epoch] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch).count(); };

  std::map<std::string, process::ChildSpec> specs;
  for (const process::ChildSpec& spec : system_specs(log_dir, *scenario, system)) {
    auto started = group.start(spec);
    if (!started) {
      complain(started.error().message);
      return 1;
    }
    incarnations.started(spec.name, started->pid, now_s());
    specs[spec.name] = spec;
  }
  if (Status up = wait_until_ready(group, observer, *scenario, 60s, [] { return !interrupted.load(); }); !up) {
    complain("the system did not start: " + up.error().message);
    return 1;
  }
  (void)commands.wait_for_readers(1, 10s);
  (void)raw_events.wait_for_readers(1, 10s);
  std::fprintf(stderr, "comuros soak: ready after %.1f s\n", now_s());

  // RSS sampling and the table, on their own thread.
  const std::vector<std::string> names = incarnations.names();
  std::atomic<int> rounds_done{0};
  std::atomic<int> current_round{0};
  std::atomic<bool> sampling{true};
  std::mutex sampler_mutex;
  std::condition_variable sampler_wake;
  print_rss_header(stdout, names);
  std::thread sampler([&] {
    double next_row = 0.0;
    std::unique_lock<std::mutex> lock(sampler_mutex);
    while (sampling) {
      const double t = now_s();
      const auto sample = incarnations.sample(t);
      if (t >= next_row) {
        print_rss_row(stdout, t, rounds_done.load(), names, sample);
        next_row = t + config->table_every_s;
      }
      sampler_wake.wait_for(lock, std::chrono::milliseconds(static_cast<int64_t>(config->sample_every_s * 1000.0)),
                            [&] { return !sampling.load(); });
    }
  });
  SoakDisruptor disruptor(*config, seed, group, specs, incarnations, observer, raw_events, now_s, current_round);
  disruptor.start();

  SoakResult result;
  result.scenario = scenario->name;
  result.seed = seed;
  result.fail_on_growth = args->has("fail-on-growth");
  const double run_end = now_s() + config->duration_s;
  for (int round = 1; !interrupted && now_s() < run_end; ++round) {
    current_round = round;
    RoundRecord record;
    record.number = round;
    record.commands = config->rounds[static_cast<size_t>(round - 1) % config->rounds.size()];
    record.started_s = now_s();
    const double round_deadline = record.started_s + config->round_timeout_s;
    // Polls `done` (and the plan for stalled steps) until done, the round's timeout, the run's end or Ctrl-C.
    auto wait = [&](const std::function<bool()>& done) {
      double next_look = 0.0;
      while (!done()) {
        const double t = now_s();
        if (interrupted || t >= round_deadline || t >= run_end) return false;
        if (t >= next_look) {
          if (const auto plan = observer.live_plan()) stalls.observe(*plan, round, t);
          next_look = t + 0.25;
        }
        std::this_thread::sleep_for(50ms);
      }
      return true;
    };
    std::vector<std::string> ids;
    bool on_time = true;
    for (size_t i = 0; on_time && i < record.commands.size(); ++i) {
      UserCommand command;
      command.id(unique_id("soak-r" + std::to_string(round) + "-c" + std::to_string(i + 1)));
      command.kind(COMMAND_SAY);
      command.source("user");
      command.text(record.commands[i]);
      command.stamp(wall_now_s());
      if (Status written = commands.write(command); !written) {
        record.detail = written.error().message;
        on_time = false;
        break;
      }
      ids.push_back(command.id());
      // Answered (a chat message about it) or planned; else sent again, same id.
      auto acknowledged = [&] {
        if (!observer.goals_of(command.id()).empty()) return true;
        const auto chat = observer.chat();
        for (auto it = chat.rbegin(); it != chat.rend(); ++it) {
          if (it->role == "task_manager" && it->ref == command.id()) return true;
        }
        return false;
      };
      while (on_time) {
        const double ack_until = now_s() + config->command_resend_s;
        const bool acked = wait([&] { return acknowledged() || now_s() >= ack_until; }) && acknowledged();
        if (acked) break;
        if (now_s() >= round_deadline || now_s() >= run_end || interrupted) {
          on_time = false;
          break;
        }
        ++record.resends;
        std::fprintf(stderr, "comuros soak: round %d: no answer to '%s' within %.0f s, sending it again\n", round,
                     command.text().c_str(), config->command_resend_s);
        (void)commands.write(command);
      }
      // Like the demo script: the next command once this one's goals started.
      on_time = on_time && wait([&] { return progress_of(observer, {command.id()}).all_started; });
    }
    if (on_time) on_time = wait([&] { return progress_of(observer, ids).all_finished; });
    record.ended_s = now_s();
    if (on_time) {
      record.outcome = "completed";
      ++rounds_done;
    } else {
      const RoundProgress progress = progress_of(observer, ids);
      record.detail += progress.states;
      if (record.ended_s >= round_deadline) {
        record.outcome = "timed-out";
        stalls.round_timed_out(round, progress.states, record.started_s, record.ended_s);
      } else {
        record.outcome = "cut-off";  // the run's end (or Ctrl-C) came first
      }
    }
    std::fprintf(stderr, "comuros soak: round %d %s after %.1f s%s%s\n", round, record.outcome.c_str(),
                 record.ended_s - record.started_s, record.outcome == "completed" ? "" : ": ", 
                 record.outcome == "completed" ? "" : record.detail.c_str());
    result.rounds.push_back(std::move(record));
    if (result.rounds.back().outcome == "completed") std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int64_t>(config->round_pause_s * 1000.0)));
  }
  if (const auto plan = observer.live_plan()) stalls.observe(*plan, current_round.load(), now_s());
  disruptor.stop();
  {
    std::lock_guard<std::mutex> lock(sampler_mutex);
    sampling = false;
  }
  sampler_wake.notify_all();
  sampler.join();
  const double t_end = now_s();
  print_rss_row(stdout, t_end, rounds_done.load(), names, incarnations.sample(t_end));
  group.stop();

  result.duration_s = t_end;
  result.disruptions = disruptor.records();
  result.processes = incarnations.summarize(config->warmup_s);
  result.stuck = stalls.stuck();
  judge(*config, result);
  if (interrupted) result.failures.push_back("interrupted (Ctrl-C) after " + std::to_string(static_cast<int>(t_end)) + " s");
  print_summary(stdout, *config, result);
  if (args->has("json")) {
    std::ofstream out(args->get("json"));
    out << to_json(*config, result, incarnations).dump(2) << "\n";
    if (!out) complain("cannot write " + args->get("json"));
  }
  std::fprintf(stderr, "comuros soak: logs in %s\n", log_dir.c_str());
  return result.failures.empty() ? 0 : 1;
}

}  // namespace

const bool registered = register_command(
    "soak",
    {"soak [--scenario S] [--config FILE] [--minutes M | --seconds S] [--seed N] [--disrupt-every S] [--warmup-s S] "
     "[--sample-every-s S] [--json FILE] [--logs DIR] [--llm SPEC] [--fail-on-growth]",
     "start the scenario's system once and loop its soak rounds (the scenario's soak.json) for the given time "
     "while seeded random faults hit it (kill -9 and restart, freeze, raw events); prints RSS per process over time "
     "and stuck tasks; exit 1 on a stuck task or a round that did not finish (with --fail-on-growth also on RSS "
     "growth over the target)",
     soak_command});

}  // namespace comuros::cli
