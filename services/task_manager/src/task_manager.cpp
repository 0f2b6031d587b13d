#include "comuros/task_manager/task_manager.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "comuros/heap_trim.h"

namespace comuros::task_manager {

TaskManager::TaskManager(dds::Participant& participant, const scenario::Scenario& scenario, TaskManagerOptions options,
                         Journal& journal)
    : scenario_(scenario),
      options_(options),
      journal_(journal),
      chat_writer_(participant, topics::kChatWriter),
      plan_writer_(participant, topics::kPlan),
      assignment_writer_(participant, topics::kTaskAssignment),
      llm_(participant, topics::kLlmRequest, topics::kLlmReply, "task-manager"),
      brain_(scenario, options.brain, journal, *this),
      participant_(participant) {
  thread_ = std::thread([this] { run(); });
  chat_reader_ = std::make_unique<dds::Reader<ChatMessage>>(participant, topics::kChat,
                                                            [this](const ChatMessage& m) { enqueue(m); });
  if (!participant.options().security_dir.empty()) {
    std::vector<std::string> robots;
    for (const auto& robot : scenario_.robots) robots.push_back(robot.name);
    identities_ = RobotIdentities::load(participant.options().security_dir, robots);
  }
  dds::Reader<RobotState>::Deadline silence;
  if (options_.robot_silence.count() > 0) {
    silence.period = options_.robot_silence;
    // Again every period while it stays silent: told once.
    silence.on_missed = [this](const RobotState& key) {
      if (!gone_robots_.insert(key.robot()).second) return;
      spdlog::warn("no robot state from {} for {} ms: lost", key.robot(), options_.robot_silence.count());
      enqueue(RobotGone{key.robot()});
    };
  }
  robot_reader_ = std::make_unique<dds::Reader<RobotState>>(
      participant, topics::kRobotState,
      [this](const RobotState& s, const GuidPrefixBytes& writer) {
        if (!speaks_for(writer, s.robot(), "robot_state")) return;
        if (gone_robots_.erase(s.robot()) > 0) spdlog::info("robot {} is back on comuros/robot_state", s.robot());
        enqueue(s);
      },
      [this](const RobotState& key, dds::InstanceGone why) {
        spdlog::info("robot {}: {} on comuros/robot_state", key.robot(),
                     why == dds::InstanceGone::kDisposed ? "disposed" : "no alive writer left (liveliness or lease)");
        gone_robots_.insert(key.robot());
        enqueue(RobotGone{key.robot()});
      },
      std::move(silence));
  status_reader_ = std::make_unique<dds::Reader<TaskStatus>>(
      participant, topics::kTaskStatus, [this](const TaskStatus& s, const GuidPrefixBytes& writer) {
        if (speaks_for(writer, s.robot(), "task_status")) enqueue(s);
      });
  event_reader_ = std::make_unique<dds::Reader<ClassifiedEvent>>(participant, topics::kClassifiedEvent,
                                                                 [this](const ClassifiedEvent& e) { enqueue(e); });
  command_reader_ = std::make_unique<dds::Reader<UserCommand>>(participant, topics::kUserCommand,
                                                               [this](const UserCommand& c) { enqueue(c); });
}

TaskManager::~TaskManager() {
  command_reader_.reset();
  event_reader_.reset();
  status_reader_.reset();
  robot_reader_.reset();
  chat_reader_.reset();
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    stopping_ = true;
  }
  queue_ready_.notify_all();
  thread_.join();
  history_replier_.reset();
}

bool TaskManager::speaks_for(const GuidPrefixBytes& writer, const std::string& robot, const char* topic) {
  if (identities_.may_speak_for(writer, robot)) return true;
  // Warn once per robot: a compromised agent may repeat this at tens of hertz.
  std::lock_guard<std::mutex> lock(queue_mutex_);
  if (impostor_warned_.insert(robot).second) {
    spdlog::warn("dropping {} about robot '{}' from a participant that is not agent.{} (DDS-Security identity check)",
                 topic, robot, robot);
  }
  return false;
}

void TaskManager::enqueue(Input input) {
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    queue_.push_back(std::move(input));
  }
  queue_ready_.notify_one();
}

void TaskManager::run() {
  if (!journal_.recovered().empty()) {
    // Re-sent assignments are volatile: wait (bounded) until the agents' readers match.
    const int robots = static_cast<int>(scenario_.robots.size());
    if (!assignment_writer_.wait_for_readers(robots, options_.agent_discovery)) {
      spdlog::warn("only {} of {} agents matched before re-sending recovered work", assignment_writer_.matched_readers(),
                   robots);
    }
  }
  brain_.recover();
  // Replaying a long journal held every record at once; they are freed now: give
  // the pages back instead of keeping the peak for the rest of the run (glibc).
  trim_heap();
  history_replier_ = std::make_unique<dds::Replier<ChatHistoryRequest, ChatHistoryReply>>(
      participant_, topics::kChatHistoryRequest, topics::kChatHistoryReply,
      [this](const ChatHistoryRequest& request, auto reply) { serve_chat_history(request, std::move(reply)); });
  while (true) {
    Input input;
    {
      std::unique_lock<std::mutex> lock(queue_mutex_);
      const bool woken = queue_ready_.wait_for(lock, std::chrono::milliseconds(250),
                                               [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      if (!woken) {
        lock.unlock();
        brain_.on_tick();
        continue;
      }
      input = std::move(queue_.front());
      queue_.pop_front();
    }
    std::visit(
        [this](const auto& item) {
          using T = std::decay_t<decltype(item)>;
          if constexpr (std::is_same_v<T, UserCommand>) brain_.on_command(item);
          else if constexpr (std::is_same_v<T, ClassifiedEvent>) brain_.on_event(item);
          else if constexpr (std::is_same_v<T, TaskStatus>) brain_.on_status(item);
          else if constexpr (std::is_same_v<T, RobotState>) brain_.on_robot_state(item);
          else if constexpr (std::is_same_v<T, RobotGone>) brain_.on_robot_gone(item.robot);
          else brain_.on_chat(item);
        },
        input);
  }
}

void TaskManager::serve_chat_history(const ChatHistoryRequest& request,
                                     std::function<void(ChatHistoryReply)> reply) const {
  const std::size_t max = std::clamp<std::size_t>(request.max_messages(), 1, 1000);
  ChatPage page = brain_.chat_page(request.after(), max);
  ChatHistoryReply out;
  out.messages(std::move(page.messages));
  out.last(page.last);
  out.more(page.more);
  reply(std::move(out));
}

Expected<LlmReply> TaskManager::ask_model(const LlmRequest& request, std::chrono::milliseconds timeout) {
  return llm_.call(request, timeout);
}

void TaskManager::assign(const TaskAssignment& assignment) {
  if (Status written = assignment_writer_.write(assignment); !written) {
    spdlog::error("cannot dispatch {} to {}: {}", assignment.task_id(), assignment.robot(), written.error().message);
  }
}

void TaskManager::chat(const ChatMessage& message) {
  if (Status written = chat_writer_.write(message); !written) spdlog::error("{}", written.error().message);
}

void TaskManager::publish(const Plan& plan) {
  if (Status written = plan_writer_.write(plan); !written) spdlog::error("{}", written.error().message);
}

}  // namespace comuros::task_manager
