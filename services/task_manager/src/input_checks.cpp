#include "comuros/task_manager/input_checks.h"

#include <cmath>

#include "comuros/dds/sample_checks.h"
#include "comuros/text.h"

namespace comuros::task_manager {

namespace {

Error invalid(const std::string& what) { return make_error(ErrorCode::kInvalidArgument, what); }

Status check_string(const std::string& value, const std::string& field, std::size_t max) {
  return dds::check_text_field(value, field, max);
}

std::string known_list(const std::set<std::string>& names) {
  return text::join(std::vector<std::string>(names.begin(), names.end()), ", ");
}

}  // namespace

Status check_command(const UserCommand& command, const InputLimits& limits) {
  if (command.kind() != COMMAND_SAY && command.kind() != COMMAND_EVENT && command.kind() != COMMAND_HUMAN_DONE) {
    return invalid("unknown command kind " + std::to_string(static_cast<int>(command.kind())) +
                   " (say, event or human_done)");
  }
  if (Status s = check_string(command.id(), "the command id", limits.max_name_bytes); !s) return s;
  if (Status s = check_string(command.source(), "the sender name", limits.max_name_bytes); !s) return s;
  if (Status s = check_string(command.ref(), "the step reference", limits.max_name_bytes); !s) return s;
  if (command.text().size() > limits.max_command_bytes) {
    return invalid("the message is too long (" + std::to_string(command.text().size()) + " bytes, at most " +
                   std::to_string(limits.max_command_bytes) + "); please send it in shorter parts");
  }
  if (!text::valid_utf8(command.text())) {
    return invalid("the message is not valid UTF-8 text; please send it again as plain text");
  }
  return Status::ok();
}

Status check_robot_state(const RobotState& state, const std::set<std::string>& robots, const InputLimits& limits) {
  if (Status s = check_string(state.robot(), "robot", limits.max_name_bytes); !s) return s;
  if (robots.count(state.robot()) == 0) {
    return invalid("robot '" + state.robot() + "' is not a robot of this scenario (known: " + known_list(robots) + ")");
  }
  if (!std::isfinite(state.stamp())) return invalid("stamp is not finite");
  for (const auto& [value, field] : {std::pair{&state.type(), "type"}, std::pair{&state.mode(), "mode"},
                                     std::pair{&state.current_task(), "current_task"}}) {
    if (Status s = check_string(*value, field, limits.max_name_bytes); !s) return s;
  }
  return dds::check_robot_body(state.pose(), state.battery(), state.descriptors(), state.carrying(), state.holding(),
                               limits.max_list_entries, limits.max_name_bytes);
}

Status check_task_status(const TaskStatus& status, const InputLimits& limits) {
  switch (status.state()) {
    case TASK_PENDING:
    case TASK_IN_PROGRESS:
    case TASK_COMPLETED:
    case TASK_INTERRUPTED:
    case TASK_FAILED:
    case TASK_CANCELLED:
      break;
    default:
      return invalid("unknown task state " + std::to_string(static_cast<int>(status.state())));
  }
  if (Status s = check_string(status.task_id(), "task_id", limits.max_name_bytes); !s) return s;
  if (Status s = check_string(status.robot(), "robot", limits.max_name_bytes); !s) return s;
  if (Status s = check_string(status.assignment_id(), "assignment_id", limits.max_name_bytes); !s) return s;
  if (Status s = check_string(status.detail(), "detail", limits.max_detail_bytes); !s) return s;
  return Status::ok();
}

Status check_event(const ClassifiedEvent& event, const InputLimits& limits) {
  if (Status s = check_string(event.id(), "event id", limits.max_name_bytes); !s) return s;
  if (Status s = check_string(event.source(), "event source", limits.max_name_bytes); !s) return s;
  if (Status s = check_string(event.text(), "event text", limits.max_command_bytes); !s) return s;
  if (Status s = check_string(event.reason(), "event reason", limits.max_detail_bytes); !s) return s;
  return dds::check_observations(event.observations(), limits.max_list_entries, limits.max_name_bytes);
}

}  // namespace comuros::task_manager
