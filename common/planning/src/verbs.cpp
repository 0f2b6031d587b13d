#include "comuros/planning/verbs.h"

#include <algorithm>

namespace comuros::planning {

namespace {

std::vector<Atom> ground_adds(const PrimitiveSchema& prim, const std::string& robot,
                              const std::vector<std::string>& values) {
  std::vector<Atom> out;
  for (const auto& p : prim.add)
    if (auto a = instantiate(p, robot, values)) out.push_back(*a);
  return out;
}

bool contains_all(const std::vector<Atom>& have, const std::vector<Atom>& need) {
  for (const auto& n : need)
    if (std::find(have.begin(), have.end(), n) == have.end()) return false;
  return true;
}

// Every assignment of `choices` to `n` argument slots.
void assignments(std::size_t n, const std::vector<std::string>& choices, std::vector<std::string>& cur,
                 std::vector<std::vector<std::string>>& out) {
  if (cur.size() == n) {
    out.push_back(cur);
    return;
  }
  for (const auto& c : choices) {
    cur.push_back(c);
    assignments(n, choices, cur, out);
    cur.pop_back();
  }
}

}  // namespace

const char* verb_text(Verb verb) {
  switch (verb) {
    case Verb::kGo: return "go to";
    case Verb::kCarry: return "carry";
    case Verb::kPick: return "pick";
    case Verb::kTake: return "take";
    case Verb::kPlace: return "place";
    case Verb::kPush: return "push";
    case Verb::kSit: return "sit";
    case Verb::kStand: return "stand";
    case Verb::kFind: return "find";
    case Verb::kStop: return "stop";
    case Verb::kGive: return "give";
    case Verb::kSearch: return "search";
  }
  return "?";
}

std::string render(const Clause& c) {
  std::string s = c.resume ? "resume " : "";
  switch (c.verb) {
    case Verb::kGo: return s + "go to " + c.target;
    case Verb::kCarry: return s + "carry " + c.object + " to " + c.target;
    case Verb::kPick: return s + "pick " + c.object;
    case Verb::kTake: return s + "take " + c.object + " from " + c.target;
    case Verb::kPlace: return s + "place " + c.object + " on " + c.target;
    case Verb::kPush: return s + "push " + c.object + " into " + c.target;
    case Verb::kFind: return s + "find " + c.object;
    case Verb::kGive:
      return s + "give " + (c.each_kind.empty() ? c.object : c.object_words) + " to " +
             (c.each_kind.empty() ? c.target : "each " + c.each_kind);
    case Verb::kSearch: return s + "search " + c.target;
    case Verb::kSit:
    case Verb::kStand:
    case Verb::kStop: return s + verb_text(c.verb);
  }
  return s;
}

std::optional<std::vector<Atom>> clause_goal(const Clause& c, const std::string& r) {
  switch (c.verb) {
    case Verb::kGo:
      if (r.empty()) return std::nullopt;
      return std::vector<Atom>{{"at", {r, c.target}}};
    case Verb::kCarry:
      if (r.empty()) return std::vector<Atom>{{"at", {c.object, c.target}}};
      return std::vector<Atom>{{"at", {c.object, c.target}}, {"on", {c.object, r}}};
    case Verb::kPick:
    case Verb::kTake:
      if (r.empty()) return std::nullopt;
      return std::vector<Atom>{{"holding", {r, c.object}}};
    case Verb::kPlace:
    case Verb::kPush: return std::vector<Atom>{{"on", {c.object, c.target}}};
    case Verb::kSit:
      if (r.empty()) return std::nullopt;
      return std::vector<Atom>{{"sitting", {r}}};
    case Verb::kStand:
      if (r.empty()) return std::nullopt;
      return std::vector<Atom>{{"standing", {r}}};
    case Verb::kFind:
      if (r.empty()) return std::nullopt;
      return std::vector<Atom>{{"seen", {r, c.object}}};
    case Verb::kGive:
      if (!c.each_kind.empty()) return std::vector<Atom>{};  // a standing order: its instances are the goals
      return std::vector<Atom>{{"at", {c.object, c.target}}, {"on_floor", {c.object}}};
    case Verb::kSearch:
      if (r.empty()) return std::nullopt;
      return std::vector<Atom>{{"searched", {r, c.target}}};
    case Verb::kStop: return std::vector<Atom>{};
  }
  return std::nullopt;
}

std::vector<Atom> clause_effects(const Clause& c, const std::string& r) {
  switch (c.verb) {
    case Verb::kGo: return {{"at", {r, c.target}}};
    case Verb::kCarry: return {{"at", {c.object, c.target}}, {"at", {r, c.target}}};
    case Verb::kPick:
    case Verb::kTake: return {{"holding", {r, c.object}}};
    case Verb::kPlace:
    case Verb::kPush: return {{"on", {c.object, c.target}}};
    case Verb::kSit: return {{"sitting", {r}}};
    case Verb::kStand: return {{"standing", {r}}};
    case Verb::kFind: return {{"seen", {r, c.object}}};
    case Verb::kGive: return {{"at", {c.object, c.target}}, {"on_floor", {c.object}}};
    case Verb::kSearch: return {{"searched", {r, c.target}}};
    case Verb::kStop: return {};
  }
  return {};
}

std::optional<Clause> clause_of_call(const PrimitiveSchema& prim, const std::string& robot,
                                     const std::vector<std::string>& values) {
  std::vector<Atom> adds = ground_adds(prim, robot, values);
  std::vector<std::string> choices = values;
  choices.push_back("");
  // Most specific verbs first: carry_to also moves the robot, but it is a carry;
  // a drop-off also moves the object, but it is left there (a give).
  for (Verb v : {Verb::kGive, Verb::kCarry, Verb::kPush, Verb::kPlace, Verb::kTake, Verb::kPick, Verb::kFind,
                 Verb::kSearch, Verb::kSit, Verb::kStand, Verb::kGo}) {
    if ((v == Verb::kPush) != (prim.verb == "push")) continue;  // a push is only what says so
    for (const auto& object : choices) {
      for (const auto& target : choices) {
        Clause c;
        c.verb = v;
        c.robot = robot;
        c.object = object;
        c.target = target;
        bool needs_object = v == Verb::kCarry || v == Verb::kPlace || v == Verb::kPush || v == Verb::kPick ||
                            v == Verb::kTake || v == Verb::kFind || v == Verb::kGive;
        bool needs_target = v == Verb::kCarry || v == Verb::kPlace || v == Verb::kPush || v == Verb::kGo ||
                            v == Verb::kTake || v == Verb::kGive || v == Verb::kSearch;
        if (needs_object == object.empty() || needs_target == target.empty()) continue;
        if (v == Verb::kTake && (target == object || prim.args.size() < 2)) continue;  // "from" is an argument of its own
        if (contains_all(adds, clause_effects(c, robot))) return c;
      }
    }
  }
  return std::nullopt;
}

std::optional<Call> call_for_clause(const Clause& clause, const std::string& robot,
                                    const std::vector<PrimitiveSchema>& primitives) {
  std::vector<Atom> need = clause_effects(clause, robot);
  if (need.empty()) return std::nullopt;
  std::vector<std::string> choices;
  if (!clause.object.empty()) choices.push_back(clause.object);
  if (!clause.target.empty()) choices.push_back(clause.target);
  std::optional<Call> best;
  std::size_t best_adds = 0;
  for (const auto& prim : primitives) {
    if ((clause.verb == Verb::kPush) != (prim.verb == "push")) continue;
    std::vector<std::vector<std::string>> all;
    std::vector<std::string> cur;
    assignments(prim.args.size(), choices, cur, all);
    for (const auto& values : all) {
      std::vector<Atom> adds = ground_adds(prim, robot, values);
      if (!contains_all(adds, need)) continue;
      // Taking from somewhere needs a primitive that is told where from.
      if (clause.verb == Verb::kTake && std::find(values.begin(), values.end(), clause.target) == values.end()) continue;
      if (clause.verb == Verb::kPick && prim.args.size() > 1) continue;  // plain pick: off the floor
      bool better = !best || prim.args.size() < best->primitive->args.size() ||
                    (prim.args.size() == best->primitive->args.size() && adds.size() < best_adds);
      if (better) {
        best = Call{&prim, values};
        best_adds = adds.size();
      }
    }
  }
  return best;
}

}  // namespace comuros::planning
