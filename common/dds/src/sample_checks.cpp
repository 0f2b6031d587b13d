#include "comuros/dds/sample_checks.h"

#include <cmath>

#include "comuros/text.h"

namespace comuros::dds {

Status check_text_field(const std::string& value, const std::string& field, std::size_t max_bytes) {
  if (value.size() > max_bytes) {
    return make_error(ErrorCode::kInvalidArgument, field + " is too long (" + std::to_string(value.size()) +
                                                       " bytes, at most " + std::to_string(max_bytes) + ")");
  }
  if (!text::valid_utf8(value)) return make_error(ErrorCode::kInvalidArgument, field + " is not valid UTF-8");
  return Status::ok();
}

Status check_observations(const std::vector<Observation>& observations, std::size_t max_entries,
                          std::size_t max_name_bytes) {
  if (observations.size() > max_entries) {
    return make_error(ErrorCode::kInvalidArgument, "more than " + std::to_string(max_entries) + " observations");
  }
  for (const Observation& o : observations) {
    for (const auto& [value, field] : {std::pair{&o.object(), "observation object"},
                                       std::pair{&o.relation(), "observation relation"},
                                       std::pair{&o.support(), "observation support"}}) {
      if (Status s = check_text_field(*value, field, max_name_bytes); !s) return s;
    }
    if (o.has_position() && (!std::isfinite(o.x()) || !std::isfinite(o.y()))) {
      return make_error(ErrorCode::kInvalidArgument, "observation of '" + o.object() + "': position is not finite");
    }
    if (!(o.confidence() >= 0.0 && o.confidence() <= 1.0)) {
      return make_error(ErrorCode::kInvalidArgument, "observation of '" + o.object() + "': confidence " +
                                                         std::to_string(o.confidence()) + " is outside 0..1");
    }
  }
  return Status::ok();
}

Status check_robot_body(const Pose2D& pose, double battery, const std::vector<KeyValue>& descriptors,
                        const std::vector<std::string>& carrying, const std::vector<std::string>& holding,
                        std::size_t max_entries, std::size_t max_name_bytes) {
  if (!std::isfinite(pose.x()) || !std::isfinite(pose.y()) || !std::isfinite(pose.theta())) {
    return make_error(ErrorCode::kInvalidArgument, "pose is not finite (" + std::to_string(pose.x()) + ", " +
                                                       std::to_string(pose.y()) + ", " + std::to_string(pose.theta()) + ")");
  }
  if (!(battery >= 0.0 && battery <= 1.0)) {
    return make_error(ErrorCode::kInvalidArgument, "battery " + std::to_string(battery) + " is outside 0..1");
  }
  if (descriptors.size() > max_entries || carrying.size() > max_entries || holding.size() > max_entries) {
    return make_error(ErrorCode::kInvalidArgument,
                      "descriptors, carrying or holding has more than " + std::to_string(max_entries) + " entries");
  }
  for (const KeyValue& pair : descriptors) {
    if (Status s = check_text_field(pair.key(), "a descriptor key", max_name_bytes); !s) return s;
    if (Status s = check_text_field(pair.value(), "descriptor '" + pair.key() + "'", max_name_bytes); !s) return s;
  }
  for (const auto* list : {&carrying, &holding}) {
    for (const std::string& object : *list) {
      if (Status s = check_text_field(object, "an object name", max_name_bytes); !s) return s;
    }
  }
  return Status::ok();
}

}  // namespace comuros::dds
