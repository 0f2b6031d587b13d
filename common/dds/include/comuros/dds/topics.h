// Every topic of the system: name, type and QoS profile. README.md lists them.
#pragma once

#include <chrono>
#include <string>

#include "comuros/dds/types.h"

namespace comuros::topics {

using dds::QosOptions;
using dds::TopicDef;
using namespace std::chrono_literals;

// Humans and the task manager.
inline const TopicDef<ChatMessage> kChat{"comuros/chat", QosOptions::history(2000)};
// The same topic as every writer writes it: a late joiner gets each writer's
// last 100 lines (the task manager serves the whole recent chat on request),
// while readers keep 2000 (all writers' histories arrive at once). Each line a
// writer keeps is its memory: 2000 lines of 40 characters were +0.85 MB.
inline const TopicDef<ChatMessage> kChatWriter{"comuros/chat", QosOptions::history(100)};
inline const TopicDef<ChatHistoryRequest> kChatHistoryRequest{"comuros/chat/history/request", QosOptions::command(64)};
inline const TopicDef<ChatHistoryReply> kChatHistoryReply{"comuros/chat/history/reply", QosOptions::command(64)};
inline const TopicDef<UserCommand> kUserCommand{"comuros/user_command", QosOptions::command(256)};
inline const TopicDef<Plan> kPlan{"comuros/plan", QosOptions::state()};
inline const TopicDef<TaskAssignment> kTaskAssignment{"comuros/task_assignment", QosOptions::command(64)};
// Keyed per robot (one instance each, however many tasks): the last 64 per
// robot reach a late joiner (a restarted task manager ignores those it applied).
inline const TopicDef<TaskStatus> kTaskStatus{"comuros/task_status", QosOptions::history(64)};

// Robots and services. Who is gone: a Reader's gone callback, when the
// writer's participant is dropped after its lease (COMUROS_LEASE_MS); who is
// silent: a Reader's deadline. An agent writes its robot's state at least every
// 2 s (each driver state, unchanged ones at most once a second; every
// driver-state deadline while its driver is gone): it offers 3 s.
inline constexpr std::chrono::milliseconds kRobotStateDeadline{3000};
inline const TopicDef<RobotState> kRobotState{"comuros/robot_state", QosOptions::state().with_deadline(kRobotStateDeadline)};
inline const TopicDef<ServiceStatus> kServiceStatus{"comuros/services", QosOptions::state()};

// Events. Transient-local with a bounded history: a classifier (or task
// manager) that restarts gets the recent events it missed while it was down
// from the writers that are still alive; both drop repeats by event id.
inline const TopicDef<RawEvent> kRawEvent{"comuros/event/raw", QosOptions::history(64)};
inline const TopicDef<ClassifiedEvent> kClassifiedEvent{"comuros/event/classified", QosOptions::history(64)};

// LLM gateway (request/reply).
inline const TopicDef<LlmRequest> kLlmRequest{"comuros/llm/request", QosOptions::command(256)};
inline const TopicDef<LlmReply> kLlmReply{"comuros/llm/reply", QosOptions::command(256)};

// Driver interface: one set of topics per robot, comuros/driver/<robot>/...,
// so that an agent and its driver match only each other: with one set shared
// by all robots every agent matched and received every driver's traffic, O(N^2)
// for the team (docs/performance.md, "Per-robot driver topics").
//   goal, result      agent -> driver -> agent, request/reply
//   feedback, cancel  driver -> agent, agent -> driver
//   state             driver -> agent: written at least once a second, offering
//                     kDriverStateDeadline (a driver outside this facade must
//                     offer a deadline of at most this, docs/dds.md)
//   agent             agent -> driver: the agent's RobotState again (the same
//                     sample it writes on kRobotState), so that a driver can tell
//                     its agent is gone or silent without reading every robot's state
inline constexpr std::chrono::milliseconds kDriverStateDeadline{2000};
struct DriverTopics {
  TopicDef<DriverGoal> goal;
  TopicDef<DriverFeedback> feedback;
  TopicDef<DriverResult> result;
  TopicDef<DriverCancel> cancel;
  TopicDef<DriverState> state;
  TopicDef<RobotState> agent;
};
// Throws ConfigError when `robot` cannot be part of a topic name (empty, or a
// character other than letters, digits, '_' and '-').
DriverTopics driver_topics(const std::string& robot);
// The robot of a per-robot driver topic's name ("comuros/driver/burger1/goal" ->
// "burger1"), or "" when `name` is not one.
std::string driver_topic_robot(const std::string& name);
inline const TopicDef<FormationState> kFormationState{"comuros/formation/state", QosOptions::state()};

// World simulation.
inline const TopicDef<WorldState> kWorldState{"comuros/world/state", QosOptions::state()};
inline const TopicDef<WorldCommand> kWorldCommand{"comuros/world/command", QosOptions::command(256)};
inline const TopicDef<WorldReply> kWorldReply{"comuros/world/reply", QosOptions::command(256)};

}  // namespace comuros::topics
