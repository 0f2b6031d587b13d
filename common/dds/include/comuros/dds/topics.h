// Every topic of the system: name, type and QoS profile. README.md lists them.
#pragma once

#include <chrono>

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

// Driver interface (per robot, robot name inside each sample).
inline const TopicDef<DriverGoal> kDriverGoal{"comuros/driver/goal", QosOptions::command(64)};
inline const TopicDef<DriverFeedback> kDriverFeedback{"comuros/driver/feedback", QosOptions::command(16)};
inline const TopicDef<DriverResult> kDriverResult{"comuros/driver/result", QosOptions::command(64)};
inline const TopicDef<DriverCancel> kDriverCancel{"comuros/driver/cancel", QosOptions::command(64)};
// A driver writes its state at least once a second and offers 2 s: a driver
// outside this facade must offer a deadline of at most this (docs/dds.md).
inline constexpr std::chrono::milliseconds kDriverStateDeadline{2000};
inline const TopicDef<DriverState> kDriverState{"comuros/driver/state", QosOptions::state().with_deadline(kDriverStateDeadline)};
inline const TopicDef<FormationState> kFormationState{"comuros/formation/state", QosOptions::state()};

// World simulation.
inline const TopicDef<WorldState> kWorldState{"comuros/world/state", QosOptions::state()};
inline const TopicDef<WorldCommand> kWorldCommand{"comuros/world/command", QosOptions::command(256)};
inline const TopicDef<WorldReply> kWorldReply{"comuros/world/reply", QosOptions::command(256)};

}  // namespace comuros::topics
