// Natural-language commands and step texts -> goals made of clauses.
// Why: one parser for planning (commands, goal texts) and for the program
// writer (step texts), so the planner's step texts always parse back.
//
// Understood clause forms (robot name optional in front, "resume"/"continue"
// optional before the verb):
//   go to|walk to|move to|goto|navigate to ... <target>
//   carry|bring|transport|deliver <object> ... to <target>
//   pick [up]|grab|grasp|lift <object>
//   take|unload|pick <object> from|off <target>   (from a carrier or a place)
//   place|put|drop|load <object> on|onto|in|into|at <target>
//   sit [down] | stand [up] | find|look for|search for|locate <object> | stop
//   give|hand [over]|leave|drop off <object> to|at|with <target>   (off the carrier, left there)
//   search|survey|scan|sweep <area> [for <what>]
//   give <object> to each|every <kind> [found]   (a standing order: one goal per <kind> the team finds)
// Clauses are separated by , ; . "and" "then". A clause that names another
// robot starts a new goal ("waffle go to the bottle and burger go home").
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "comuros/planning/text.h"

namespace comuros::planning {

enum class Verb { kGo, kCarry, kPick, kTake, kPlace, kPush, kSit, kStand, kFind, kStop, kGive, kSearch };

struct Clause {
  Verb verb = Verb::kGo;
  std::string robot;   // actor: named in the clause, inherited, or the default robot ("" = not fixed)
  std::string object;  // canonical object name (carry, pick, place, find)
  std::string target;  // canonical entity name or point constant (go, carry, place)
  bool resume = false;
  std::string text;    // the clause as written
  // A standing order ("give a first aid kit to each survivor"): the kind of
  // target ("survivor") and the words naming the kind of object ("first aid
  // kit"); the clause itself has no target and is not planned directly.
  std::string each_kind;
  std::string object_words;
};

struct ParsedGoal {
  std::string text;     // the goal's part of the command, as written
  std::string robot;    // robot named for the goal ("" = to be allocated)
  std::vector<Clause> clauses;
  std::string problem;  // non-empty: why the goal could not be understood
};

// `default_robot` is the actor when the text names none (the robot of a
// program, the assignee of a goal); "you"/"your back" refer to the actor.
std::vector<ParsedGoal> parse_command(std::string_view text, const Lexicon& lexicon,
                                      const std::string& default_robot = "");

// "go to, walk to, carry ... to, pick, place ... on, sit, stand, stop" (for messages).
std::string understood_verbs();

}  // namespace comuros::planning
