// Primitive schemas: a robot type's primitives with STRIPS-like preconditions
// and effects, read from data (robots/types/<type>.json, passed in the context).
// Why: preconditions/effects are data so a new robot type needs no C++ change.
//
// Fact pattern syntax (one string each):  pred(term, term, ...)
//   terms: `self` (the executing robot), an argument name of the primitive,
//          or `?` (any constant; only in "del").
//   A precondition may be a disjunction "sitting(target) | place(target)".
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "comuros/expected.h"
#include "comuros/planning/facts.h"

namespace comuros::planning {

enum class ArgType { kTarget, kObject, kRobot, kPlace, kNumber, kString };

struct ArgDecl {
  std::string name;
  ArgType type = ArgType::kTarget;
};

struct Term {
  enum class Kind { kSelf, kArg, kWildcard };
  Kind kind = Kind::kSelf;
  std::size_t arg = 0;  // index into the primitive's args when kind == kArg
};

struct Pattern {
  std::string pred;
  std::vector<Term> terms;
};

struct PrimitiveSchema {
  std::string name;
  std::vector<ArgDecl> args;
  std::vector<std::vector<Pattern>> pre;  // all must hold; each is a disjunction
  std::vector<Pattern> add;
  std::vector<Pattern> del;
  // The command verb the primitive performs when its effects alone cannot tell
  // ("push": a push into a box adds on(O,T) like a place, without holding O); "" = by effects.
  std::string verb;

  // True when the primitive only moves its robot (adds nothing but at(self, ...)).
  // The step builder keeps a motion together with the action it prepares.
  bool is_motion() const;
};

// Parses one primitive declaration; `where` names it for errors
// ("context.robots[0].primitives[2]").
Expected<PrimitiveSchema> parse_primitive(const nlohmann::json& decl, const std::string& where);
Expected<std::vector<PrimitiveSchema>> parse_primitives(const nlohmann::json& list, const std::string& where);

// Parses "pred(a, b)" against the primitive's argument names.
Expected<Pattern> parse_pattern(std::string_view text, const std::vector<ArgDecl>& args, bool allow_wildcard,
                                const std::string& where);

// Ground atom of a pattern for a robot and argument values; nullopt if it has a wildcard.
std::optional<Atom> instantiate(const Pattern& p, const std::string& self, const std::vector<std::string>& values);
// The constant a non-wildcard term stands for, as `matches` compares it: the
// robot for self, the argument's value for an argument (self when out of range).
const std::string& term_value(const Term& t, const std::string& self, const std::vector<std::string>& values);
// Whether `atom` matches the pattern (wildcards match anything).
bool matches(const Pattern& p, const std::string& self, const std::vector<std::string>& values, const Atom& atom);

}  // namespace comuros::planning
