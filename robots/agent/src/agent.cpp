#include "comuros/agent/agent.h"

#include <spdlog/spdlog.h>

#include "comuros/clock.h"
#include "comuros/dds/sample_checks.h"
#include "comuros/ids.h"

namespace comuros::agent {

namespace {

const char* const kStoppedByTaskManager = "stopped by task manager";

bool same_state(const DriverState& a, const DriverState& b) {
  auto same_pose = a.pose().x() == b.pose().x() && a.pose().y() == b.pose().y() && a.pose().theta() == b.pose().theta();
  bool same_descriptors = a.descriptors().size() == b.descriptors().size();
  for (std::size_t i = 0; same_descriptors && i < a.descriptors().size(); ++i) {
    same_descriptors = a.descriptors()[i].key() == b.descriptors()[i].key() &&
                       a.descriptors()[i].value() == b.descriptors()[i].value();
  }
  return same_pose && same_descriptors && a.carrying() == b.carrying() && a.holding() == b.holding() &&
         a.battery() == b.battery();
}

// Only the pose and the battery differ: what a moving robot's states do.
bool only_motion_changed(const DriverState& before, const DriverState& now) {
  DriverState moved = now;
  moved.pose(before.pose());
  moved.battery(before.battery());
  return same_state(before, moved);
}

std::string shorten(const std::string& text, std::size_t limit = 160) {
  if (text.size() <= limit) return text;
  return text.substr(0, limit - 3) + "...";
}

}  // namespace

AgentCore::AgentCore(AgentConfig config, LlmPort& llm, DriverPort& driver, AgentOutputs& outputs)
    : config_(std::move(config)),
      llm_(llm),
      outputs_(outputs),
      runner_(config_.robot.name, config_.robot.primitives, driver, config_.limits) {
  worker_ = std::thread([this] { work(); });
}

AgentCore::~AgentCore() { stop(); }

bool AgentCore::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return current_ != nullptr;
}

void AgentCore::on_assignment(const TaskAssignment& assignment) {
  if (assignment.robot() != config_.robot.name) return;
  if (assignment.kind() != STEP_TASK && assignment.kind() != STEP_STOP) return;  // humans' steps are not ours
  std::vector<std::shared_ptr<Command>> dropped;
  std::shared_ptr<CancelToken> cancel_running;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    if (!seen_.insert(assignment.assignment_id())) return;  // each assignment once
    auto command = std::make_shared<Command>();
    command->assignment = assignment;
    if (assignment.kind() == STEP_STOP) {
      for (auto it = queue_.begin(); it != queue_.end();) {
        if ((*it)->assignment.kind() == STEP_TASK) {
          dropped.push_back(*it);
          it = queue_.erase(it);
        } else {
          ++it;
        }
      }
      if (current_ && current_->assignment.kind() == STEP_TASK) {
        current_->token->cancel(kStoppedByTaskManager);
        cancel_running = current_->token;
        command->stop_detail = "stopped " + current_->assignment.task_id();
      } else {
        command->stop_detail = "nothing was running";
      }
      if (!dropped.empty()) command->stop_detail += "; dropped " + std::to_string(dropped.size()) + " queued task(s)";
    }
    queue_.push_back(std::move(command));
  }
  wake_.notify_all();
  if (cancel_running) {
    const std::string goal = runner_.cancel("stop requested", &cancel_running->flag);
    spdlog::info("{}: stop requested; cancelling {}", config_.robot.name, goal.empty() ? "(no goal running)" : goal);
  }
  for (const auto& command : dropped) {
    publish_status(command->assignment, TASK_CANCELLED, "dropped: a stop arrived before it started");
  }
}

void AgentCore::on_driver_state(const DriverState& state) {
  if (state.robot() != config_.robot.name) return;
  // A broken or foreign driver's sample is not passed on: the last good state stays.
  constexpr std::size_t kMaxEntries = 64, kMaxNameBytes = 256;
  if (Status checked = dds::check_robot_body(state.pose(), state.battery(), state.descriptors(), state.carrying(),
                                             state.holding(), kMaxEntries, kMaxNameBytes);
      !checked) {
    spdlog::warn("{}: dropped a driver state: {}", config_.robot.name, checked.error().message);
    return;
  }
  std::lock_guard<std::mutex> lock(state_mutex_);
  // An unchanged state is passed on at most once a second: the steady
  // stream is how the task manager and the driver tell this agent is alive
  // (a killed process's DDS instances do not always end on this stack).
  const auto now = std::chrono::steady_clock::now();
  if (!driver_gone_ && driver_state_ && same_state(*driver_state_, state) &&
      now - last_published_ < std::chrono::seconds(1)) {
    return;
  }
  // A moving robot's pose changes with every driver state (10 Hz from the
  // simulated driver), and every reader of robot states (the task manager
  // above all) gets each: 100 moving robots made 1 000 a second. A new pose
  // alone goes out at most every moving_state_period (when set); it is kept, so the
  // next state written carries it: the one a finished step writes at once
  // (publish_status), or the once-a-second refresh.
  if (!driver_gone_ && driver_state_ && only_motion_changed(*driver_state_, state) &&
      now - last_published_ < config_.moving_state_period) {
    driver_state_ = state;
    return;
  }
  if (driver_gone_) spdlog::info("{}: its driver is back", config_.robot.name);
  driver_gone_ = false;
  driver_state_ = state;
  publish_robot_state_locked();
}

void AgentCore::on_driver_gone(const std::string& why) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  if (!driver_gone_) spdlog::warn("{}: not available: {}", config_.robot.name, why);
  driver_gone_ = true;
  publish_robot_state_locked();
}

void AgentCore::set_mode(const std::string& mode, const std::string& task) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  if (mode_ == mode && current_task_ == task) return;
  mode_ = mode;
  current_task_ = task;
  publish_robot_state_locked();
}

// Only what the driver reported, plus what the agent itself knows (mode, task).
void AgentCore::publish_robot_state_locked() {
  if (!driver_state_) return;
  RobotState state;
  state.robot(config_.robot.name);
  state.type(config_.robot.type);
  state.pose(driver_state_->pose());
  state.descriptors(driver_state_->descriptors());
  state.carrying(driver_state_->carrying());
  state.holding(driver_state_->holding());
  state.battery(driver_state_->battery());
  // A robot without its driver can do nothing: the task manager replans its work.
  const bool available = !offline_ && !driver_gone_;
  state.mode(offline_ ? "offline" : driver_gone_ ? "driver_gone" : mode_);
  state.current_task(available ? current_task_ : "");
  state.available(available);
  state.stamp(wall_now_s());
  last_published_ = std::chrono::steady_clock::now();
  outputs_.robot_state(state);
}

void AgentCore::publish_status(const TaskAssignment& assignment, TaskState state, const std::string& detail) {
  TaskStatus status;
  status.task_id(assignment.task_id());
  status.robot(config_.robot.name);
  status.assignment_id(assignment.assignment_id());
  status.state(state);
  status.detail(detail);
  status.stamp(wall_now_s());
  outputs_.task_status(status);
  if (state == TASK_IN_PROGRESS || state == TASK_PENDING) return;
  // The task manager plans on only from a state stamped after a finished step
  // (BrainOptions::fresh_state_wait): send it now, already idle.
  std::lock_guard<std::mutex> lock(state_mutex_);
  if (current_task_ == assignment.task_id()) {
    mode_ = "idle";
    current_task_.clear();
  }
  publish_robot_state_locked();
}

void AgentCore::say(const std::string& text, const std::string& ref) {
  ChatMessage message;
  message.id(unique_id(config_.robot.name));
  message.stamp(wall_now_s());
  message.role(CHAT_ROBOT);
  message.source(config_.robot.name);
  message.text(shorten(text, 240));
  message.ref(ref);
  outputs_.chat(message);
}

void AgentCore::work() {
  for (;;) {
    std::shared_ptr<Command> command;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      command = queue_.front();
      queue_.pop_front();
      current_ = command;
    }
    if (command->assignment.kind() == STEP_STOP) {
      finish_stop(*command);
    } else {
      execute_task(*command);
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      current_.reset();
    }
  }
}

void AgentCore::finish_stop(const Command& command) {
  publish_status(command.assignment, TASK_COMPLETED, command.stop_detail);
}

void AgentCore::execute_task(Command& command) {
  const TaskAssignment& assignment = command.assignment;
  const std::string& task = assignment.text();
  CancelToken& token = *command.token;
  set_mode("busy", assignment.task_id());
  publish_status(assignment, TASK_IN_PROGRESS, "writing the program");
  say("starting: " + task, assignment.task_id());

  CommandRequest request;
  request.task = task;
  request.resume = !assignment.resumes().empty();
  request.team_step = !assignment.team_id().empty();
  request.progress = [&](const std::string& what) { publish_status(assignment, TASK_IN_PROGRESS, what); };
  if (request.resume) {
    const auto interrupted = runner_.interrupted_call();
    spdlog::info("{}: {} resumes goal {}{}", config_.robot.name, assignment.task_id(), assignment.resumes(),
                 interrupted ? "; will resume " + *interrupted : "; nothing of it was interrupted here");
  }
  const CommandOutcome outcome = run_command(config_.robot, config_.world, request, llm_, runner_, token.flag);
  TaskState state = outcome.state;
  std::string detail = outcome.detail;
  if (state == TASK_INTERRUPTED || (token.flag && state != TASK_COMPLETED)) {
    state = TASK_INTERRUPTED;
    detail = token.why().empty() ? std::string(kStoppedByTaskManager) : token.why();
  }
  publish_status(assignment, state, detail);
  switch (state) {
    case TASK_COMPLETED: say("done: " + task, assignment.task_id()); break;
    case TASK_INTERRUPTED: say("stopped: " + task, assignment.task_id()); break;
    default: say("failed: " + task + ": " + shorten(detail), assignment.task_id()); break;
  }
  set_mode("idle", "");
}

void AgentCore::stop() {
  std::vector<std::shared_ptr<Command>> dropped;
  std::shared_ptr<CancelToken> running;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ || !worker_.joinable()) return;
    stopping_ = true;
    dropped.assign(queue_.begin(), queue_.end());
    queue_.clear();
    if (current_ && current_->assignment.kind() == STEP_TASK) {
      current_->token->cancel("agent shutting down");
      running = current_->token;
    }
  }
  wake_.notify_all();
  if (running) (void)runner_.cancel("agent shutting down", &running->flag);
  for (const auto& command : dropped) {
    if (command->assignment.kind() == STEP_TASK) {
      publish_status(command->assignment, TASK_CANCELLED, "agent shutting down");
    }
  }
  worker_.join();
  std::lock_guard<std::mutex> lock(state_mutex_);
  offline_ = true;
  publish_robot_state_locked();
}

}  // namespace comuros::agent
