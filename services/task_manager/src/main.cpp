// comuros-task-manager --scenario SPEC [--journal FILE] [--journal-sync before-effects|every-record|none]
//                      [--profile json|comuros-text] [--temperature T] [--history-turns N]
//                      [--robot-wait SECONDS]   (hold planning until every robot reported, at most this long)
//                      [--failure-settle SECONDS] (a failure's replan waits this long for the robot's event)
//                      [--watchdog SECONDS] (a step in progress without progress this long is flagged; 0 = off)
//                      [--live-finished-goals N] (finished goals kept in the live plan; older ones leave it)
//                      [--chat-kept N] (chat messages kept in memory for the chat interface)
#include <spdlog/spdlog.h>

#include "comuros/scenario/scenario.h"
#include "comuros/service/args.h"
#include "comuros/service/service.h"
#include "comuros/task_manager/journal.h"
#include "comuros/task_manager/task_manager.h"

namespace {

double number_option(const comuros::service::Args& args, const std::string& name, double fallback, double min,
                     double max, const char* example) {
  if (!args.has(name)) return fallback;
  double value = 0;
  try {
    size_t used = 0;
    value = std::stod(args.get(name), &used);
    if (used != args.get(name).size()) throw std::invalid_argument(name);
  } catch (const std::exception&) {
    throw comuros::ConfigError("--" + name + " '" + args.get(name) + "' is not a number (example: " + example + ")");
  }
  if (value < min || value > max) {
    throw comuros::ConfigError("--" + name + " " + args.get(name) + " is out of range [" + std::to_string(min) + ", " +
                               std::to_string(max) + "]");
  }
  return value;
}

int task_manager_main(int argc, char** argv) {
  using namespace comuros;
  auto args = service::Args::parse(argc, argv,
                                   {"scenario", "temperature", "journal", "journal-sync", "profile", "history-turns", "robot-wait",
                                    "failure-settle", "watchdog", "live-finished-goals", "chat-kept"});
  if (!args) throw ConfigError(args.error().message);
  auto loaded = scenario::load(args->get("scenario", "hardware_experiment"));
  if (!loaded) throw ConfigError(loaded.error().message);
  task_manager::TaskManagerOptions options;
  options.brain.temperature = number_option(*args, "temperature", 0.5, 0.0, 2.0, "0.5");
  options.brain.history.recent_turns =
      static_cast<size_t>(number_option(*args, "history-turns", 20, 1, 1000, "20"));
  options.brain.robot_discovery = std::chrono::milliseconds(
      static_cast<int64_t>(1000 * number_option(*args, "robot-wait", 10, 0, 600, "10")));
  options.brain.failure_settle = std::chrono::milliseconds(
      static_cast<int64_t>(1000 * number_option(*args, "failure-settle", 1.5, 0, 60, "1.5")));
  options.brain.watchdog = std::chrono::milliseconds(
      static_cast<int64_t>(1000 * number_option(*args, "watchdog", 60, 0, 86400, "60")));
  options.brain.live_finished_goals =
      static_cast<size_t>(number_option(*args, "live-finished-goals", 10, 0, 100000, "10"));
  options.brain.chat_kept = static_cast<size_t>(number_option(*args, "chat-kept", 1000, 1, 1000000, "1000"));
  auto profile = task_manager::parse_profile(args->get("profile", "json"));
  if (!profile) throw ConfigError("--profile: " + profile.error().message);
  options.brain.profile = *profile;
  const auto sync = task_manager::parse_journal_sync(args->get("journal-sync", "before-effects"));
  if (!sync) throw ConfigError("--journal-sync: " + sync.error().message);
  const std::filesystem::path journal_path =
      args->has("journal") ? std::filesystem::path(args->get("journal")) : task_manager::default_journal_path();
  auto journal = task_manager::Journal::open(journal_path, *sync);
  if (!journal) throw ConfigError(journal.error().message);
  if (!(*journal)->recovery_problem().empty()) spdlog::error("{}", (*journal)->recovery_problem());
  spdlog::info("journal {} ({} records recovered)", journal_path.string(), (*journal)->recovered().size());
  service::Service service("task-manager", "task-manager");
  task_manager::TaskManager manager(service.participant(), *loaded, options, **journal);
  service.announce("ready");
  service.wait_for_stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return comuros::service::run_main("task-manager", task_manager_main, argc, argv); }
