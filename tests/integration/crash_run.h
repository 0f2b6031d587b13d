// Crash harness: a scenario's whole system as separate processes (the same
// processes `comuros demo` starts), one of them killed with SIGKILL at a
// seeded random moment and started again, while this test process watches
// what crosses DDS: driver goals/results/cancels, assignments and classified
// events (demo_run.h's Timeline), task status, the latest plan, services and
// the chat. Assertions are on that traffic, never on log text.
//
// The moment of the kill is a delay drawn from a window after a trigger seen
// on DDS; the seed is printed (COMUROS_CRASH_SEED=S reproduces a run).
#pragma once

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <random>

#include "comuros/dds/writer.h"
#include "comuros/scenario/scenario.h"
#include "demo_run.h"

namespace comuros::testing {

class CrashRun {
 public:
  // `scenario_spec`: "hardware_experiment" or "formation_transport", optionally "#variant".
  CrashRun(const std::string& name, const std::string& scenario_name, std::map<std::string, std::vector<std::string>> extra_args = {})
      : isolation_(make_isolation()),
        participant_(participant_options(isolation_, "crash-observer")),
        work_(std::filesystem::temp_directory_path() / ("comuros-crash-" + name + "-" + std::to_string(getpid()))),
        group_(work_ / "logs"),
        commands_(participant_, topics::kUserCommand) {
    std::filesystem::remove_all(work_);
    std::filesystem::create_directories(work_ / "logs");
    seed_ = seed_from_env();
    rng_.seed(seed_);
    std::cout << "[crash] " << name << ": seed " << seed_ << " (COMUROS_CRASH_SEED=" << seed_ << " reproduces it)"
              << std::endl;
    const std::filesystem::path bin(COMUROS_BIN_DIR);
    const std::string scenario = std::string(COMUROS_SOURCE_DIR) + "/scenarios/" + scenario_name + "/scenario.json";
    const std::map<std::string, std::string> env{{"COMUROS_DOMAIN", std::to_string(isolation_.domain_id)},
                                                 {"COMUROS_PARTITION", isolation_.partition},
                                                 {"COMUROS_HOME", COMUROS_SOURCE_DIR}};
    auto add = [&](const std::string& service, const std::string& exe, std::vector<std::string> args) {
      for (const std::string& a : extra_args[service]) args.push_back(a);
      specs_[service] = {service, bin / exe, std::move(args), env};
      order_.push_back(service);
    };
    add("world-sim", "comuros-world-sim", {"--scenario", scenario, "--snapshot", (work_ / "world.snapshot").string()});
    add("llm-gateway", "comuros-llm-gateway", {});
    add("event-classifier", "comuros-event-classifier", {"--scenario", scenario});
    add("task-manager", "comuros-task-manager", {"--scenario", scenario, "--journal", (work_ / "tm.journal").string()});
    auto loaded = scenario::load(scenario);
    if (loaded) {
      for (const scenario::RobotSpec& robot : loaded->robots) {
        robots_.push_back(robot.name);
        add("driver-sim/" + robot.name, "comuros-driver-sim", {"--scenario", scenario, "--robot", robot.name});
        add("robot-agent/" + robot.name, "comuros-robot-agent", {"--scenario", scenario, "--robot", robot.name});
      }
    }
    observe();  // after robots_: the driver topics are per robot
  }
  ~CrashRun() {
    group_.stop();
    if (::testing::Test::HasFailure()) keep_ = true;
    status_.reset();
    services_.reset();
    chat_.reset();
    plans_.reset();
    if (keep_) {
      std::cout << "[crash] logs kept in " << work_ << std::endl;
      return;
    }
    std::error_code ignored;
    std::filesystem::remove_all(work_, ignored);
  }

  uint64_t seed() const { return seed_; }
  const std::vector<std::string>& robots() const { return robots_; }
  // Keep the logs (call when a test fails).
  void keep_logs() { keep_ = true; }

  // Starts every process and waits until each said "ready" and every robot reported a state.
  bool start(std::chrono::seconds timeout = std::chrono::seconds(60)) {
    for (const std::string& name : order_) {
      auto started = group_.start(specs_[name]);
      if (!started) return false;
      pids_[name] = started->pid;
    }
    const bool up = eventually([&] {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const std::string& name : order_)
        if (ready_pids_[name].count(pids_[name]) == 0) return false;
      return robot_states_.size() >= robots_.size();
    }, timeout);
    return up && commands_.wait_for_readers(1, std::chrono::seconds(10));
  }

  // SIGKILL, then waits until the process is reaped.
  bool kill_process(const std::string& name) {
    std::cout << "[crash] SIGKILL " << name << " (pid " << pids_[name] << ") at " << elapsed_s() << " s" << std::endl;
    killed_ = name;
    killed_at_ = std::chrono::steady_clock::now();
    if (::kill(pids_[name], SIGKILL) != 0) return false;
    const std::string log_name = current_log_name(name);
    return eventually([&] {
      for (const auto& [exited, status] : group_.reap())
        if (exited == log_name) return true;
      return false;
    }, std::chrono::seconds(10));
  }
  // Starts it again (as a supervisor's restart policy would) and waits until it is ready.
  bool restart_process(const std::string& name, std::chrono::seconds timeout = std::chrono::seconds(30)) {
    process::ChildSpec again = specs_[name];
    again.name = name + "#" + std::to_string(++restarts_[name]);
    auto started = group_.start(again);
    if (!started) return false;
    pids_[name] = started->pid;
    std::cout << "[crash] restarted " << name << " (pid " << started->pid << ") at " << elapsed_s() << " s"
              << std::endl;
    return eventually([&] {
      std::lock_guard<std::mutex> lock(mutex_);
      return ready_pids_[name].count(pids_[name]) > 0;
    }, timeout);
  }

  // A seeded random delay in [0, window].
  std::chrono::milliseconds random_delay(std::chrono::milliseconds window) {
    std::uniform_int_distribution<long> pick(0, window.count());
    const std::chrono::milliseconds delay(pick(rng_));
    moment_ = delay;
    std::cout << "[crash] kill moment: " << delay.count() << " ms into a " << window.count() << " ms window" << std::endl;
    return delay;
  }

  void say(const std::string& id, const std::string& text) {
    UserCommand command;
    command.id(id);
    command.kind(COMMAND_SAY);
    command.source("user");
    command.text(text);
    (void)commands_.write(command);
  }

  // A plan goal's state by the user command that set it.
  std::optional<TaskState> goal_state(const std::string& origin) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!plan_) return std::nullopt;
    for (const PlanGoal& g : plan_->goals())
      if (g.origin() == origin) return g.state();
    return std::nullopt;
  }
  bool goal_started(const std::string& origin) {
    const auto state = goal_state(origin);
    return state && (*state == TASK_IN_PROGRESS || *state == TASK_COMPLETED);
  }
  bool goals_completed(const std::vector<std::string>& origins) {
    for (const std::string& origin : origins)
      if (goal_state(origin) != TASK_COMPLETED) return false;
    return true;
  }
  std::optional<Plan> plan() {
    std::lock_guard<std::mutex> lock(mutex_);
    return plan_;
  }
  // TaskStatus samples seen for (step, robot), in order.
  std::vector<TaskState> statuses(const std::string& step, const std::string& robot) {
    std::lock_guard<std::mutex> lock(mutex_);
    return status_log_[step + "/" + robot];
  }
  // Whether `robot` reported `state` for any step.
  bool robot_reported(const std::string& robot, TaskState state) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [key, states] : status_log_)
      if (key.size() > robot.size() && key.compare(key.size() - robot.size(), robot.size(), robot) == 0 &&
          std::find(states.begin(), states.end(), state) != states.end())
        return true;
    return false;
  }
  bool chat_contains(const std::string& part) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const std::string& line : chat_log_)
      if (line.find(part) != std::string::npos) return true;
    return false;
  }
  std::optional<RobotState> robot_state(const std::string& robot) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto found = robot_states_.find(robot);
    if (found == robot_states_.end()) return std::nullopt;
    return found->second;
  }
  // The primitives each robot's driver was asked for, goal ids counted once.
  std::vector<std::string> driver_calls(const std::string& robot) {
    std::lock_guard<std::mutex> lock(timeline.mutex);
    std::vector<std::string> out;
    std::set<std::string> seen;
    for (const Timeline::Entry& e : timeline.entries)
      if (e.what == "goal" && e.robot == robot && seen.insert(e.goal_id).second) out.push_back(e.primitive);
    return out;
  }
  // Every (step, robot) got one assignment id: no step was dispatched twice.
  std::vector<std::string> steps_assigned_twice() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> out;
    for (const auto& [key, ids] : assignment_ids_)
      if (ids.size() > 1) out.push_back(key);
    return out;
  }

  std::string dump() {
    std::string out = timeline.dump();
    std::lock_guard<std::mutex> lock(mutex_);
    if (plan_) {
      for (const auto& g : plan_->goals()) out += "goal " + g.id() + " (" + g.origin() + ") state " + std::to_string(g.state()) + "\n";
      for (const auto& s : plan_->steps())
        out += "step " + s.id() + " " + s.task() + " state " + std::to_string(s.state()) + " " + s.detail() + "\n";
    }
    out += "chat:\n";
    for (const std::string& line : chat_log_) out += "  " + line + "\n";
    out += "seed " + std::to_string(seed_) + ", logs " + work_.string() + "\n";
    return out;
  }
  // One line of figures per run (tools/crash-sweep.sh adds them up); keeps the logs of a failed run.
  void report(bool completed) {
    if (!completed) keep_ = true;
    const double after_kill = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at_).count();
    std::cout << "[crash] figures: process=" << killed_ << " seed=" << seed_ << " moment_ms=" << moment_.count()
              << " completed=" << (completed ? "yes" : "no") << " done_after_kill_s=" << after_kill
              << " total_s=" << elapsed_s() << std::endl;
  }
  double elapsed_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  }

  Timeline timeline;

 private:
  static uint64_t seed_from_env() {
    if (const char* text = std::getenv("COMUROS_CRASH_SEED"); text != nullptr && *text != '\0') {
      return std::strtoull(text, nullptr, 10);
    }
    return std::random_device{}();
  }
  std::string current_log_name(const std::string& name) {
    const int n = restarts_[name];
    return n == 0 ? name : name + "#" + std::to_string(n);
  }

  void observe() {
    // The Timeline readers of demo_run.h's DemoRun, without its `comuros demo` child.
    goals_ = std::make_unique<dds::DriverTopicReaders<DriverGoal>>(participant_, robots_, &topics::DriverTopics::goal, [this](const DriverGoal& g) {
      timeline.add({"goal", g.robot(), g.primitive(), g.goal_id(), -1, g.resume() ? "resume" : ""});
    });
    results_ = std::make_unique<dds::DriverTopicReaders<DriverResult>>(participant_, robots_, &topics::DriverTopics::result, [this](const DriverResult& r) {
      timeline.add({"result", r.robot(), "", r.goal_id(), static_cast<int>(r.code()), r.message()});
    });
    cancels_ = std::make_unique<dds::DriverTopicReaders<DriverCancel>>(participant_, robots_, &topics::DriverTopics::cancel, [this](const DriverCancel& c) {
      timeline.add({"cancel", c.robot(), "", c.goal_id(), -1, c.reason()});
    });
    assignments_ = std::make_unique<dds::Reader<TaskAssignment>>(participant_, topics::kTaskAssignment, [this](const TaskAssignment& a) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!assignment_ids_[a.task_id() + "/" + a.robot()].insert(a.assignment_id()).second) return;
      }
      timeline.add({"assignment", a.robot(), a.kind() == STEP_STOP ? "stop" : "task", a.task_id(), -1, a.text()});
    });
    events_ = std::make_unique<dds::Reader<ClassifiedEvent>>(participant_, topics::kClassifiedEvent, [this](const ClassifiedEvent& e) {
      timeline.add({"event", e.source(), "", e.id(), e.relevant() ? 1 : 0, e.text()});
    });
    status_ = std::make_unique<dds::Reader<TaskStatus>>(participant_, topics::kTaskStatus, [this](const TaskStatus& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      auto& log = status_log_[s.task_id() + "/" + s.robot()];
      if (log.empty() || log.back() != s.state()) log.push_back(s.state());
    });
    plans_ = std::make_unique<dds::Reader<Plan>>(participant_, topics::kPlan, [this](const Plan& p) {
      std::lock_guard<std::mutex> lock(mutex_);
      // A restarted task manager continues the journaled revisions.
      if (!plan_ || p.revision() >= plan_->revision()) plan_ = p;
    });
    services_ = std::make_unique<dds::Reader<ServiceStatus>>(participant_, topics::kServiceStatus, [this](const ServiceStatus& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (s.state() == "ready") ready_pids_[s.name()].insert(s.pid());
    });
    robots_reader_ = std::make_unique<dds::Reader<RobotState>>(participant_, topics::kRobotState, [this](const RobotState& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      robot_states_[s.robot()] = s;
    });
    chat_ = std::make_unique<dds::Reader<ChatMessage>>(participant_, topics::kChat, [this](const ChatMessage& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      chat_log_.push_back(m.source() + ": " + m.text());
    });
  }

  Isolation isolation_;
  dds::Participant participant_;
  std::filesystem::path work_;
  process::ProcessGroup group_;
  dds::Writer<UserCommand> commands_;
  uint64_t seed_ = 0;
  std::mt19937_64 rng_;
  bool keep_ = false;
  std::string killed_;
  std::chrono::steady_clock::time_point killed_at_ = std::chrono::steady_clock::now();
  std::chrono::milliseconds moment_{0};
  const std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  std::map<std::string, process::ChildSpec> specs_;
  std::vector<std::string> order_;
  std::vector<std::string> robots_;
  std::map<std::string, pid_t> pids_;
  std::map<std::string, int> restarts_;

  std::mutex mutex_;
  std::map<std::string, std::set<long>> ready_pids_;
  std::map<std::string, std::set<std::string>> assignment_ids_;
  std::map<std::string, std::vector<TaskState>> status_log_;
  std::map<std::string, RobotState> robot_states_;
  std::vector<std::string> chat_log_;
  std::optional<Plan> plan_;

  std::unique_ptr<dds::DriverTopicReaders<DriverGoal>> goals_;
  std::unique_ptr<dds::DriverTopicReaders<DriverResult>> results_;
  std::unique_ptr<dds::DriverTopicReaders<DriverCancel>> cancels_;
  std::unique_ptr<dds::Reader<TaskAssignment>> assignments_;
  std::unique_ptr<dds::Reader<ClassifiedEvent>> events_;
  std::unique_ptr<dds::Reader<TaskStatus>> status_;
  std::unique_ptr<dds::Reader<Plan>> plans_;
  std::unique_ptr<dds::Reader<ServiceStatus>> services_;
  std::unique_ptr<dds::Reader<RobotState>> robots_reader_;
  std::unique_ptr<dds::Reader<ChatMessage>> chat_;
};

}  // namespace comuros::testing
