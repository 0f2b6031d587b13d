// The topics of `comuros bench scale`'s raw DDS baseline (comuros-bench-peer):
// the types and QoS profiles of the system's task_assignment and task_status,
// under names of their own so a baseline never mixes with a system's samples.
#pragma once

#include "comuros/dds/topics.h"

namespace comuros::bench {

inline const dds::TopicDef<TaskAssignment> kPeerAssignment{"comuros/bench/peer_assignment", topics::kTaskAssignment.qos};
inline const dds::TopicDef<TaskStatus> kPeerStatus{"comuros/bench/peer_status", topics::kTaskStatus.qos};

}  // namespace comuros::bench
