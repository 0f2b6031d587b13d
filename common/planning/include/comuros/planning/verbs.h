// The meaning of clauses in the fact language, shared by the planner (goals),
// the step builder (step texts) and the program writer (primitive calls).
// Why: one table keeps "what a clause means" consistent in all three places.
//
//   clause                 goal facts                      facts one call must add
//   go to T     (robot R)  at(R,T)                         at(R,T)
//   carry O to T (R)       at(O,T), on(O,R)                at(O,T), at(R,T)
//   pick O      (R)        holding(R,O)                    holding(R,O)
//   place O on T           on(O,T)                         on(O,T)
//   sit / stand (R)        sitting(R) / standing(R)        same
//   find O      (R)        seen(R,O)                       seen(R,O)
//   give O to T            at(O,T), on_floor(O)            at(O,T), on_floor(O)
//   search A    (R)        searched(R,A)                   searched(R,A)
//   stop                   (none: becomes a stop step)
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "comuros/planning/command_parser.h"
#include "comuros/planning/domain.h"
#include "comuros/planning/facts.h"

namespace comuros::planning {

// Canonical clause text: "go to bottle", "carry green_object to (4,0)", "place green_object on robot_dog".
std::string render(const Clause& clause);
const char* verb_text(Verb verb);  // "go to", "pick", ...

// Facts that hold once the clause is done when `robot` does it. For a clause
// whose facts name the actor, an empty robot gives nullopt (the planner then
// offers one alternative per robot).
std::optional<std::vector<Atom>> clause_goal(const Clause& clause, const std::string& robot);

// Facts the one primitive call performing the clause must add.
std::vector<Atom> clause_effects(const Clause& clause, const std::string& robot);

// The clause a ground primitive call performs (for step texts); nullopt if none fits.
std::optional<Clause> clause_of_call(const PrimitiveSchema& prim, const std::string& robot,
                                     const std::vector<std::string>& values);

// The primitive call performing a clause among a robot's primitives.
struct Call {
  const PrimitiveSchema* primitive = nullptr;
  std::vector<std::string> values;
};
std::optional<Call> call_for_clause(const Clause& clause, const std::string& robot,
                                    const std::vector<PrimitiveSchema>& primitives);

}  // namespace comuros::planning
