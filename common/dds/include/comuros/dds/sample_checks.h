// Checks shared by every service that takes samples from other participants
// (the task manager, the event classifier): anything on the domain can write
// a topic, so strings are bounded and valid UTF-8, numbers finite. The
// errors name the field and never quote the value (it may be huge or binary).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <comuros_idl/Common.h>
#include <comuros_idl/Event.h>

#include "comuros/expected.h"

namespace comuros::dds {

// `value` is valid UTF-8 of at most `max_bytes`.
Status check_text_field(const std::string& value, const std::string& field, std::size_t max_bytes);

// At most `max_entries` observations; names within `max_name_bytes`, valid
// UTF-8; a position, when given, finite; confidence in 0..1.
Status check_observations(const std::vector<Observation>& observations, std::size_t max_entries,
                          std::size_t max_name_bytes);

// What a robot reports of itself (robot_state, driver state): a finite pose,
// battery in 0..1, at most `max_entries` descriptors / carried / held objects,
// every string within `max_name_bytes` and valid UTF-8.
Status check_robot_body(const Pose2D& pose, double battery, const std::vector<KeyValue>& descriptors,
                        const std::vector<std::string>& carrying, const std::vector<std::string>& holding,
                        std::size_t max_entries, std::size_t max_name_bytes);

}  // namespace comuros::dds
