// Standing orders and priorities: goals that come from what the team finds.
// Why: "give a first aid kit to each survivor" cannot be planned when it is
// said (no survivor is known yet); each survivor the team later finds becomes
// a goal of its own, in the order they were found, and the person may move
// one of them to the front ("survivor 3 looks worse, help them first").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "comuros/planning/command_parser.h"
#include "comuros/planning/world.h"

namespace comuros::planning {

struct StandingOrder {
  std::string goal_id;       // the goal whose text holds the order
  std::string robot;         // who gives ("" = to be allocated)
  std::string kind;          // the kind of recipient: "survivor"
  std::string object_words;  // the kind of thing given: "first aid kit"
};

// The standing order a clause expresses, if it is one.
std::optional<StandingOrder> standing_order_of(const Clause& clause, const std::string& goal_id);

// Whether an object is of a kind: its name is the kind or starts with "<kind>_",
// or one of its aliases has the kind as a word ("survivor 3").
bool is_of_kind(const ObjectInfo& object, const std::string& kind);
// Whether an object is named by the words: its name with spaces, or an alias.
bool is_named_by(const ObjectInfo& object, const std::string& words);

// An instance of a standing order: "quadruped give kit_2 to survivor_2", or
// why it cannot be (no kit left).
struct OrderInstance {
  std::string text;
  std::string target;
  std::string problem;
};

// Instances due now: one per known object of the order's kind that no goal
// serves yet (`served`: targets of give clauses of all goals), in the order
// the events of this round name them, then in the world's order; each takes
// the first object of the order's thing on the giver's carrier that no goal
// uses yet (`used`). `served` and `used` are updated.
std::vector<OrderInstance> due_instances(const World& world, const StandingOrder& order,
                                         std::vector<std::string>& served, std::vector<std::string>& used);

// "survivor 3 seems more serious, help him first", "prioritise survivor_3":
// the entity to serve first, when the command asks for a priority and names
// one (an object, a place or a point). nullopt when it is not such a command.
std::optional<std::string> priority_target(std::string_view command, const Lexicon& lexicon);

}  // namespace comuros::planning
