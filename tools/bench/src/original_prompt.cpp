#include "comuros/bench/original_prompt.h"

#include "comuros/task_manager/text_prompt.h"

namespace comuros::bench {

using nlohmann::json;

json original_planning_messages(const task_manager::PlanningInput& input,
                                 const std::vector<task_manager::ChatTurn>& all_turns) {
  task_manager::PlanningInput whole = input;
  whole.history = all_turns;  // every turn, uncut: the original kept no bound
  whole.history_summary.clear();
  json messages = task_manager::text_planning_messages(whole);
  // The original put the chat history into the dynamic prompt a second time
  // (once as context, once as "the conversation so far"), plus the time.
  std::string second = "Conversation so far:\n";
  for (const task_manager::ChatTurn& turn : all_turns) second += turn.role + " " + turn.source + ": " + turn.text + "\n";
  second += "Current time: Hours: 14, Minutes: 00, Seconds: 00\n";
  messages[1]["content"] = messages[1]["content"].get<std::string>() + "\n" + second;
  return messages;
}

}  // namespace comuros::bench
