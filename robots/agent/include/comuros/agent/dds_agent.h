// The agent on DDS: the LLM gateway and the driver through request/reply,
// assignments and driver state in, task status, chat and robot state out.
#pragma once

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "comuros/agent/agent.h"
#include "comuros/dds/participant.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/request_reply.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"

namespace comuros::agent {

struct DdsAgentOptions {
  std::chrono::milliseconds code_timeout{20000};      // one LLM call
  std::chrono::milliseconds driver_timeout{120000};   // one primitive
  std::chrono::milliseconds driver_discovery{5000};   // waiting for a driver to be matched
  std::chrono::milliseconds cancel_grace{10000};      // after a cancel, how long to wait for the driver's result
  // The deadline requested on the robot's DriverState (drivers write it at
  // least once a second and offer topics::kDriverStateDeadline): silent this
  // long = gone: a running primitive fails at once, as the robot's state then
  // says "driver_gone". At least kDriverStateDeadline (Reader refuses a shorter one).
  std::chrono::milliseconds driver_silence{2500};
};

// LlmPort over comuros/llm/request|reply, route robot_code.
class DdsLlmPort : public LlmPort {
 public:
  DdsLlmPort(dds::Participant& participant, const std::string& robot, std::chrono::milliseconds timeout);
  Expected<std::string> generate(const nlohmann::json& messages, const nlohmann::json& context) override;

 private:
  dds::Requester<LlmRequest, LlmReply> requester_;
  std::chrono::milliseconds timeout_;
};

// DriverPort over the robot's comuros/driver/<robot>/goal|result and .../cancel.
class DdsDriverPort : public DriverPort {
 public:
  DdsDriverPort(dds::Participant& participant, const std::string& robot, const topics::DriverTopics& link,
                const DdsAgentOptions& options);
  ~DdsDriverPort() override;  // joins calls abandoned after a cancel
  PrimitiveResult execute(const DriverCall& call, const std::atomic<bool>& cancel) override;
  void cancel(const std::string& goal_id, const std::string& reason) override;
  // The robot's DriverState: alive (a sample) or gone (no writer left, e.g.
  // the driver was killed, or silent past the deadline).
  void on_driver_state(bool alive);

 private:
  struct PendingCall;
  // The longest a waiting call sleeps without news (a guard, not a poll:
  // every change it waits for wakes it).
  static constexpr std::chrono::seconds kLongestSleep{60};
  void wake_pending();
  std::string robot_;
  bool driver_alive() const { return driver_present_.load(); }
  std::atomic<bool> driver_present_{true};  // until its DriverState says otherwise (no state yet says nothing)
  std::mutex driver_back_mutex_;
  std::condition_variable driver_back_;  // the driver's state came back after it was gone
  DdsAgentOptions options_;
  std::string goal_topic_;   // for messages
  std::string state_topic_;
  dds::Requester<DriverGoal, DriverResult> requester_;
  dds::Writer<DriverCancel> cancel_writer_;
  std::mutex abandoned_mutex_;
  std::vector<std::thread> abandoned_;
  std::mutex pending_mutex_;
  std::shared_ptr<PendingCall> pending_;  // the call execute() waits for, if any
};

class DdsOutputs : public AgentOutputs {
 public:
  DdsOutputs(dds::Participant& participant, const topics::DriverTopics& link);
  void task_status(const TaskStatus& status) override;
  void chat(const ChatMessage& message) override;
  void robot_state(const RobotState& state) override;

 private:
  std::mutex mutex_;
  dds::Writer<TaskStatus> status_writer_;
  dds::Writer<ChatMessage> chat_writer_;
  dds::Writer<RobotState> state_writer_;
  dds::Writer<RobotState> driver_link_writer_;  // the same state, to the robot's driver only
};

class DdsAgent {
 public:
  DdsAgent(dds::Participant& participant, AgentConfig config, DdsAgentOptions options = {});
  ~DdsAgent();  // stop()
  void stop();  // cancels a running program first
  AgentCore& core() { return *core_; }

 private:
  topics::DriverTopics link_;  // this robot's driver topics
  DdsLlmPort llm_;
  DdsDriverPort driver_;
  DdsOutputs outputs_;
  std::unique_ptr<AgentCore> core_;
  // Readers last: their callbacks use everything above.
  std::unique_ptr<dds::Reader<TaskAssignment>> assignments_;
  std::unique_ptr<dds::Reader<DriverState>> driver_states_;
};

ArgKind to_arg_kind(CallArg::Kind kind);
Arg to_arg(const CallArg& arg);
CallArg from_arg(const Arg& arg);

}  // namespace comuros::agent
