#include "comuros/agent/dds_agent.h"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "comuros/dds/names.h"

namespace comuros::agent {

ArgKind to_arg_kind(CallArg::Kind kind) {
  switch (kind) {
    case CallArg::Kind::kString: return ARG_STRING;
    case CallArg::Kind::kPoint: return ARG_POINT;
    case CallArg::Kind::kNumber: return ARG_NUMBER;
    case CallArg::Kind::kBool: return ARG_BOOL;
  }
  return ARG_NONE;
}

Arg to_arg(const CallArg& arg) {
  Arg out;
  out.name(arg.name);
  out.kind(to_arg_kind(arg.kind));
  out.text(arg.text);
  out.number(arg.number);
  out.x(arg.x);
  out.y(arg.y);
  out.flag(arg.flag);
  return out;
}

CallArg from_arg(const Arg& arg) {
  CallArg out;
  out.name = arg.name();
  switch (arg.kind()) {
    case ARG_NUMBER: out.kind = CallArg::Kind::kNumber; break;
    case ARG_POINT: out.kind = CallArg::Kind::kPoint; break;
    case ARG_BOOL: out.kind = CallArg::Kind::kBool; break;
    default: out.kind = CallArg::Kind::kString; break;
  }
  out.text = arg.text();
  out.number = arg.number();
  out.x = arg.x();
  out.y = arg.y();
  out.flag = arg.flag();
  return out;
}

// --- LLM --------------------------------------------------------------------

DdsLlmPort::DdsLlmPort(dds::Participant& participant, const std::string& robot, std::chrono::milliseconds timeout)
    : requester_(participant, topics::kLlmRequest, topics::kLlmReply, "robot-agent/" + robot), timeout_(timeout) {}

Expected<std::string> DdsLlmPort::generate(const nlohmann::json& messages, const nlohmann::json& context) {
  LlmRequest request;
  request.route("robot_code");
  request.messages_json(messages.dump());
  request.schema_json("");
  request.context_json(context.dump());
  request.temperature(0.2);
  request.max_tokens(1500);
  auto reply = requester_.call(request, timeout_);
  if (!reply) return reply.error();
  if (!reply->ok()) {
    return make_error(ErrorCode::kFailed, reply->error().empty() ? std::string("gateway said not ok") : reply->error());
  }
  return reply->content();
}

// --- driver -----------------------------------------------------------------

DdsDriverPort::DdsDriverPort(dds::Participant& participant, const std::string& robot,
                             const topics::DriverTopics& link, const DdsAgentOptions& options)
    : robot_(robot),
      options_(options),
      goal_topic_(link.goal.name),
      state_topic_(link.state.name),
      requester_(participant, link.goal, link.result, "agent/" + robot),
      cancel_writer_(participant, link.cancel) {}

DdsDriverPort::~DdsDriverPort() {
  std::lock_guard<std::mutex> lock(abandoned_mutex_);
  for (auto& thread : abandoned_) thread.join();
}

struct DdsDriverPort::PendingCall {
  std::mutex mutex;
  std::condition_variable done;  // a reply, a cancel, the driver's loss: execute() looks again
  std::optional<Expected<DriverResult>> reply;
  std::atomic<bool> give_up{false};  // the call is abandoned: stop waiting and re-sending
};

void DdsDriverPort::on_driver_state(bool alive) {
  const bool was_alive = driver_present_.exchange(alive);
  if (!alive) {
    wake_pending();
  } else if (!was_alive) {
    { std::lock_guard<std::mutex> lock(driver_back_mutex_); }
    driver_back_.notify_all();
  }
}

// The state the waiting call looks at changed (an atomic set before this):
// taking the call's mutex before notifying means a wait that has just checked
// it is asleep by now, so the wake-up is not lost.
void DdsDriverPort::wake_pending() {
  std::shared_ptr<PendingCall> pending;
  {
    std::lock_guard<std::mutex> lock(pending_mutex_);
    pending = pending_;
  }
  if (!pending) return;
  { std::lock_guard<std::mutex> lock(pending->mutex); }
  pending->done.notify_all();
}

PrimitiveResult DdsDriverPort::execute(const DriverCall& call, const std::atomic<bool>& cancel) {
  if (!requester_.wait_for_service(options_.driver_discovery)) {
    return {false, "no driver is reachable on " + goal_topic_, {}};
  }
  // A driver that went away may be restarting: give it the discovery time to
  // come back (on_driver_state wakes this when it does).
  {
    std::unique_lock<std::mutex> lock(driver_back_mutex_);
    driver_back_.wait_for(lock, options_.driver_discovery, [&] { return driver_alive(); });
  }
  if (!driver_alive()) {
    return {false, "the driver of " + robot_ + " is gone (no " + state_topic_ +
                       " from it within " + std::to_string(options_.driver_discovery.count()) + " ms)", {}};
  }
  DriverGoal goal;
  goal.robot(robot_);
  goal.goal_id(call.goal_id);
  goal.primitive(call.primitive);
  std::vector<Arg> converted;
  for (const CallArg& arg : call.args) converted.push_back(to_arg(arg));
  goal.args(converted);
  goal.resume(call.resume);

  // The call runs on its own thread so that a cancel need not wait for the
  // driver's full timeout: after a cancel the driver gets `cancel_grace` to answer.
  auto pending = std::make_shared<PendingCall>();
  std::thread caller([this, goal, pending] {
    auto reply = requester_.call(goal, options_.driver_timeout, &pending->give_up);
    std::lock_guard<std::mutex> lock(pending->mutex);
    pending->reply.emplace(std::move(reply));
    pending->done.notify_all();
  });
  {
    std::lock_guard<std::mutex> current(pending_mutex_);
    pending_ = pending;
  }
  std::unique_lock<std::mutex> lock(pending->mutex);
  std::optional<std::chrono::steady_clock::time_point> cancelled_at;
  bool driver_lost = false;
  // Asleep until the reply, a cancel (cancel() wakes this), the driver's loss
  // (on_driver_state), the program's time limit or the end of the cancel grace.
  while (!pending->reply) {
    const auto wake_at = cancelled_at ? *cancelled_at + options_.cancel_grace : call.deadline;
    pending->done.wait_until(lock, std::min(wake_at, std::chrono::steady_clock::now() + kLongestSleep), [&] {
      return pending->reply.has_value() || (cancel.load() && !cancelled_at) || !driver_alive();
    });
    if (pending->reply) break;
    const auto now = std::chrono::steady_clock::now();
    if (!cancelled_at && now > call.deadline) {
      // The program's time is up while this primitive runs: stop it at the driver too.
      lock.unlock();
      this->cancel(call.goal_id, "program time limit exceeded");
      lock.lock();
      cancelled_at = now;
    }
    if (cancel.load() && !cancelled_at) cancelled_at = now;
    if (cancelled_at && now - *cancelled_at > options_.cancel_grace) break;
    // A killed driver's DriverState loses liveliness or misses its deadline
    // (every robot's driver shares the goal topic, so the topic's matches
    // cannot tell). Its goal has died with it: fail the primitive now, as the
    // robot's state says "driver_gone", instead of waiting for the driver
    // timeout, and never re-send it to a restarted driver (which would run it
    // again behind the task manager's back).
    if (!driver_alive()) {
      driver_lost = true;
      break;
    }
  }
  {
    std::lock_guard<std::mutex> current(pending_mutex_);
    pending_.reset();
  }
  if (!pending->reply) {
    pending->give_up = true;
    lock.unlock();
    requester_.wake_waiters();  // the caller thread stops waiting for the reply
    std::lock_guard<std::mutex> abandoned(abandoned_mutex_);
    abandoned_.push_back(std::move(caller));
    if (driver_lost) {
      spdlog::warn("{}: driver lost during {} ({})", robot_, call.primitive, call.goal_id);
      return {false, "failed: the driver of " + robot_ + " went away during " + call.primitive + " (no " +
                         state_topic_ + " from it); the goal is abandoned", {}};
    }
    return {false, "cancelled; the driver did not confirm within " +
                       std::to_string(options_.cancel_grace.count()) + " ms", {}};
  }
  Expected<DriverResult> reply = std::move(*pending->reply);
  lock.unlock();
  caller.join();
  if (!reply) return {false, reply.error().message, {}};
  PrimitiveResult result;
  result.ok = reply->code() == DRIVER_OK;
  result.message = reply->message();
  if (!result.ok) {
    const std::string code = comuros::to_string(reply->code());
    const std::string& said = reply->message();
    // Drivers often start their message with the code already ("cancelled: ...").
    result.message = said.empty() ? code : said.rfind(code, 0) == 0 ? said : code + ": " + said;
  }
  for (const Arg& value : reply->values()) result.values.push_back(from_arg(value));
  return result;
}

void DdsDriverPort::cancel(const std::string& goal_id, const std::string& reason) {
  DriverCancel message;
  message.robot(robot_);
  message.goal_id(goal_id);
  message.reason(reason);
  if (Status written = cancel_writer_.write(message); !written) spdlog::warn("{}", written.error().message);
  wake_pending();  // the waiting call starts its cancel grace now
}

// --- outputs ----------------------------------------------------------------

DdsOutputs::DdsOutputs(dds::Participant& participant, const topics::DriverTopics& link)
    : status_writer_(participant, topics::kTaskStatus),
      chat_writer_(participant, topics::kChatWriter),
      state_writer_(participant, topics::kRobotState),
      driver_link_writer_(participant, link.agent) {}

void DdsOutputs::task_status(const TaskStatus& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (Status written = status_writer_.write(status); !written) spdlog::warn("{}", written.error().message);
}

void DdsOutputs::chat(const ChatMessage& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (Status written = chat_writer_.write(message); !written) spdlog::warn("{}", written.error().message);
}

void DdsOutputs::robot_state(const RobotState& state) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (Status written = state_writer_.write(state); !written) spdlog::warn("{}", written.error().message);
  // The driver's copy: how it tells this agent is alive (topics::DriverTopics::agent).
  if (Status written = driver_link_writer_.write(state); !written) spdlog::warn("{}", written.error().message);
}

// --- the agent --------------------------------------------------------------

DdsAgent::DdsAgent(dds::Participant& participant, AgentConfig config, DdsAgentOptions options)
    : link_(topics::driver_topics(config.robot.name)),
      llm_(participant, config.robot.name, options.code_timeout),
      driver_(participant, config.robot.name, link_, options),
      outputs_(participant, link_) {
  const std::string robot = config.robot.name;
  core_ = std::make_unique<AgentCore>(std::move(config), llm_, driver_, outputs_);
  // Gone (no writer left) or silent past the deadline: a killed process's
  // instances do not reliably end here, so silence is what tells.
  auto driver_gone = [this, robot](const DriverState& key, const char* why) {
    if (key.robot() != robot) return;  // a misconfigured driver's instance, not ours
    driver_.on_driver_state(false);
    core_->on_driver_gone(why);
  };
  driver_states_ = std::make_unique<dds::Reader<DriverState>>(
      participant, link_.state,
      [this, robot](const DriverState& state) {
        // Only this robot's driver writes here; a sample naming another robot
        // is a misconfigured driver's: the core drops it, and it does not
        // count as this robot's driver being alive.
        if (state.robot() == robot) driver_.on_driver_state(true);
        core_->on_driver_state(state);
      },
      [driver_gone](const DriverState& key, dds::InstanceGone) { driver_gone(key, "its driver left DDS"); },
      dds::Reader<DriverState>::Deadline{options.driver_silence, [driver_gone](const DriverState& key) {
                                           driver_gone(key, "its driver is silent");
                                         }});
  assignments_ = std::make_unique<dds::Reader<TaskAssignment>>(
      participant, topics::kTaskAssignment,
      [this](const TaskAssignment& assignment) { core_->on_assignment(assignment); }, dds::Reader<TaskAssignment>::GoneCallback{},
      dds::Reader<TaskAssignment>::Deadline{}, dds::Reader<TaskAssignment>::FirstStringFilter{robot});
}

DdsAgent::~DdsAgent() { stop(); }

void DdsAgent::stop() {
  assignments_.reset();  // no new commands
  if (core_) core_->stop();
  driver_states_.reset();
}

}  // namespace comuros::agent
