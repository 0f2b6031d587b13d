// Checks on what other participants send the task manager, before any of it
// is journaled or believed. Why: anything on the DDS domain can write these
// topics (a foreign or broken participant), and one NaN pose, unknown enum
// value or megabyte string must not crash the service or replace its last
// good state. A sample that fails is dropped with a logged warning (robot
// state, task status) or refused with a reply in the chat (user command).
#pragma once

#include <cstddef>
#include <set>
#include <string>

#include <comuros_idl/Chat.h>
#include <comuros_idl/Event.h>
#include <comuros_idl/Robot.h>
#include <comuros_idl/Task.h>

#include "comuros/expected.h"

namespace comuros::task_manager {

struct InputLimits {
  // A chat command's text (the web chat refuses longer messages already:
  // comuros/chat/input.h kMaxTextBytes is the same 4000).
  std::size_t max_command_bytes = 4000;
  // Ids, robot names, modes, object names, descriptor keys and values.
  std::size_t max_name_bytes = 256;
  // A task status's detail (failure reasons, summaries).
  std::size_t max_detail_bytes = 4000;
  // Entries of a robot state's descriptors / carrying / holding.
  std::size_t max_list_entries = 64;
};

// A user command: known kind, id and source short, text within the limit and
// valid UTF-8 (refused, not repaired: a repaired command might mean
// something else). The error says what is wrong, fit to show the user.
Status check_command(const UserCommand& command, const InputLimits& limits);

// A robot's state: a robot of the scenario (`robots`), finite pose, battery
// in 0..1, short valid UTF-8 strings, bounded lists.
Status check_robot_state(const RobotState& state, const std::set<std::string>& robots, const InputLimits& limits);

// A task status: a known TaskState value, short valid UTF-8 ids, bounded detail.
Status check_task_status(const TaskStatus& status, const InputLimits& limits);

// A classified event: short valid UTF-8 id, source and reason, text within the
// command limit, bounded observations with finite positions and confidence.
Status check_event(const ClassifiedEvent& event, const InputLimits& limits);

}  // namespace comuros::task_manager
