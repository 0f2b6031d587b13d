// The raw DDS round trip between two processes, as the yardstick of the
// latency benchmark: this process writes a UserCommand-typed ping on
// comuros/bench/ping, `comuros bench dds-echo` (a child) writes it back on
// comuros/bench/pong. Both topics use the command QoS profile, the profile of
// every hop of the planning pipeline (user_command, llm request/reply,
// task_assignment, driver goal/cancel, classified events).
#pragma once

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "comuros/dds/participant.h"
#include "comuros/dds/topics.h"
#include "comuros/expected.h"
#include "comuros/process/process_group.h"

namespace comuros::cli {

inline const dds::TopicDef<UserCommand> kBenchPing{"comuros/bench/ping", dds::QosOptions::command(256)};
inline const dds::TopicDef<UserCommand> kBenchPong{"comuros/bench/pong", dds::QosOptions::command(256)};

// Starts the echo child in `group` (same domain/partition as `participant`),
// sends `count` pings one after another and returns each round trip in ms.
Expected<std::vector<double>> measure_round_trips(dds::Participant& participant, process::ProcessGroup& group,
                                                  const std::map<std::string, std::string>& child_env, int count);

}  // namespace comuros::cli
