// The task manager service on DDS: readers feed one queue, one brain thread
// (brain.h) makes every decision, so DDS threads never block on planning and
// no status update is lost while a plan is made. The journal is replayed
// before the first input is handled.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <set>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <variant>

#include "comuros/dds/reader.h"
#include "comuros/dds/request_reply.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/scenario/scenario.h"
#include "comuros/task_manager/brain.h"
#include "comuros/task_manager/journal.h"
#include "comuros/task_manager/robot_identity.h"

namespace comuros::task_manager {

struct TaskManagerOptions {
  BrainOptions brain;
  std::chrono::milliseconds agent_discovery{5000};  // wait for agents before re-sending recovered work
  // The deadline requested on comuros/robot_state: agents write their robot's
  // state at least every 2 s (and offer topics::kRobotStateDeadline); a robot
  // silent this long is lost (as if its instance had lost liveliness: a killed
  // process's instances do not reliably end on this DDS stack). 0: never.
  std::chrono::milliseconds robot_silence{4000};
};

class TaskManager final : private BrainPorts {
 public:
  TaskManager(dds::Participant& participant, const scenario::Scenario& scenario, TaskManagerOptions options,
              Journal& journal);
  ~TaskManager() override;
  TaskManager(const TaskManager&) = delete;
  TaskManager& operator=(const TaskManager&) = delete;

 private:
  struct RobotGone {
    std::string robot;
  };
  using Input = std::variant<UserCommand, ClassifiedEvent, TaskStatus, RobotState, RobotGone, ChatMessage>;

  void enqueue(Input input);
  // False (and a warning, once per robot) when the writer is not robot's agent.
  bool speaks_for(const GuidPrefixBytes& writer, const std::string& robot, const char* topic);
  void run();
  void serve_chat_history(const ChatHistoryRequest& request, std::function<void(ChatHistoryReply)> reply) const;

  Expected<LlmReply> ask_model(const LlmRequest& request, std::chrono::milliseconds timeout) override;
  void assign(const TaskAssignment& assignment) override;
  void chat(const ChatMessage& message) override;
  void publish(const Plan& plan) override;

  const scenario::Scenario& scenario_;
  TaskManagerOptions options_;
  Journal& journal_;

  dds::Writer<ChatMessage> chat_writer_;
  dds::Writer<Plan> plan_writer_;
  dds::Writer<TaskAssignment> assignment_writer_;
  dds::Requester<LlmRequest, LlmReply> llm_;
  Brain brain_;

  std::mutex queue_mutex_;
  std::condition_variable queue_ready_;
  std::deque<Input> queue_;
  bool stopping_ = false;
  std::thread thread_;
  dds::Participant& participant_;
  // Made by the brain thread once the journal is replayed, so no client gets a partial history.
  std::unique_ptr<dds::Replier<ChatHistoryRequest, ChatHistoryReply>> history_replier_;

  // Readers last: they feed the queue as soon as they exist.
  std::unique_ptr<dds::Reader<ChatMessage>> chat_reader_;
  std::set<std::string> impostor_warned_;  // guarded by queue_mutex_
  RobotIdentities identities_;  // who may speak for which robot (security on)
  // robot_reader_'s thread only: gone or silent, not heard of since (told once, and "back" once).
  std::set<std::string> gone_robots_;
  std::unique_ptr<dds::Reader<RobotState>> robot_reader_;
  std::unique_ptr<dds::Reader<TaskStatus>> status_reader_;
  std::unique_ptr<dds::Reader<ClassifiedEvent>> event_reader_;
  std::unique_ptr<dds::Reader<UserCommand>> command_reader_;
};

}  // namespace comuros::task_manager
