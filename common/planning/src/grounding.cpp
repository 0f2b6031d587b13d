#include "comuros/planning/grounding.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "comuros/planning/relevance.h"
#include "comuros/planning/verbs.h"

namespace comuros::planning {

namespace {

double dist(const Point& a, const Point& b) { return std::hypot(a.first - b.first, a.second - b.second); }

struct Constants {
  std::vector<std::string> robots, objects, places, points;
};

std::vector<std::string> values_for(ArgType t, const Constants& k, const std::string& self) {
  std::vector<std::string> out;
  auto add = [&](const std::vector<std::string>& v) {
    for (const auto& x : v)
      if (x != self) out.push_back(x);
  };
  switch (t) {
    case ArgType::kTarget:
      add(k.robots);
      add(k.objects);
      add(k.places);
      add(k.points);
      break;
    case ArgType::kObject: add(k.objects); break;
    case ArgType::kRobot: add(k.robots); break;
    case ArgType::kPlace: add(k.places); break;
    case ArgType::kNumber:
    case ArgType::kString: break;
  }
  return out;
}

void bindings(const PrimitiveSchema& prim, const Constants& k, const std::string& self, std::vector<std::string>& cur,
              std::vector<std::vector<std::string>>& out) {
  if (cur.size() == prim.args.size()) {
    out.push_back(cur);
    return;
  }
  for (const auto& v : values_for(prim.args[cur.size()].type, k, self)) {
    cur.push_back(v);
    bindings(prim, k, self, cur, out);
    cur.pop_back();
  }
}

// Whether `only` has a call of `primitive` by `robot` (its first such key is
// the first not less than the one with no arguments).
bool calls_of(const std::set<ActionKey>& only, const std::string& robot, const std::string& primitive) {
  const auto first = only.lower_bound(ActionKey{robot, primitive, {}});
  return first != only.end() && first->robot == robot && first->primitive == primitive;
}

}  // namespace

std::string GroundAction::label() const {
  if (milestone_goal >= 0) return "milestone(goal " + std::to_string(milestone_goal) + ")";
  std::string s = (primitive != nullptr ? primitive->name : std::string("?")) + "(" + robot;
  for (const auto& a : args) s += ", " + a;
  return s + ")";
}

std::set<std::string> fluent_predicates(const World& world) {
  std::set<std::string> out;
  for (const auto& r : world.robots)
    for (const auto& p : r.primitives) {
      for (const auto& a : p.add) out.insert(a.pred);
      for (const auto& d : p.del) out.insert(d.pred);
    }
  return out;
}

std::set<std::string> static_facts(const World& world) {
  std::set<std::string> s;
  for (const auto& r : world.robots) {
    s.insert(Atom{"robot", {r.name}}.str());
    for (auto it = r.properties.begin(); it != r.properties.end(); ++it)
      if (it.key().rfind("has_", 0) == 0 && it->is_boolean() && it->get<bool>()) s.insert(Atom{it.key(), {r.name}}.str());
    if (r.number("camera_range_m", 0.0) > 0.0) s.insert(Atom{"has_camera", {r.name}}.str());
    double payload = r.number("payload_kg", 0.0);
    for (const auto& o : world.objects)
      if (payload > 0.0 && o.mass_kg.value_or(0.0) <= payload) s.insert(Atom{"can_lift", {r.name, o.name}}.str());
  }
  for (const auto& o : world.objects) s.insert(Atom{"object", {o.name}}.str());
  for (const auto& p : world.places) s.insert(Atom{"place", {p.name}}.str());
  return s;
}

Problem ground(const World& world, const std::vector<PlanningGoal>& goals, const GroundingOptions& options) {
  Problem pb;
  pb.fluent_preds = fluent_predicates(world);
  pb.static_facts = static_facts(world);

  Constants k;
  for (const auto& r : world.robots) k.robots.push_back(r.name);
  for (const auto& o : world.objects) k.objects.push_back(o.name);
  for (const auto& p : world.places) k.places.push_back(p.name);
  for (const auto& g : goals)
    for (const auto& c : g.clauses)
      if (is_point_constant(c.target) &&
          std::find(k.points.begin(), k.points.end(), c.target) == k.points.end())
        k.points.push_back(c.target);
  for (const auto& p : k.points) pb.static_facts.insert(Atom{"point", {p}}.str());

  // Initial fluent facts.
  std::vector<Atom> init;
  for (const auto& r : world.robots) {
    init.push_back({r.posture == "sitting" ? "sitting" : "standing", {r.name}});
    if (r.pose) {
      for (const auto& e : world.robots)
        if (e.name != r.name && e.pose && dist(*r.pose, *e.pose) <= r.approach_distance() + 0.25)
          init.push_back({"at", {r.name, e.name}});
      for (const auto& name : k.objects) {
        auto p = world.position_of(name);
        if (p && dist(*r.pose, *p) <= r.approach_distance() + 0.25) init.push_back({"at", {r.name, name}});
      }
      for (const auto& pl : world.places)
        if (pl.position && dist(*r.pose, *pl.position) <= r.approach_distance() + 0.25)
          init.push_back({"at", {r.name, pl.name}});
      for (const auto& pt : k.points)
        if (dist(*r.pose, *parse_point_constant(pt)) <= 0.3) init.push_back({"at", {r.name, pt}});
    }
  }
  std::set<std::string> held;
  for (const auto& o : world.objects) {
    std::string on = o.on;
    if (on.empty()) {
      for (const auto& r : world.robots) {
        for (const auto& c : r.carrying)
          if (c == o.name) on = r.name;
        for (const auto& h : r.holding)
          if (h == o.name) on = "held:" + r.name;
      }
    }
    if (on.empty() && o.position) on = "floor";
    if (on == "floor") {
      init.push_back({"on_floor", {o.name}});
    } else if (on.rfind("held:", 0) == 0) {
      init.push_back({"holding", {on.substr(5), o.name}});
      held.insert(on.substr(5));
    } else if (!on.empty()) {
      init.push_back({"on", {o.name, on}});
    }
    if (auto p = world.position_of(o.name)) {
      for (const auto& pl : world.places)
        if (pl.position && dist(*p, *pl.position) <= 0.3) init.push_back({"at", {o.name, pl.name}});
      for (const auto& pt : k.points)
        if (dist(*p, *parse_point_constant(pt)) <= 0.3) init.push_back({"at", {o.name, pt}});
    }
  }
  for (const auto& r : world.robots)
    if (held.count(r.name) == 0) init.push_back({"hand_empty", {r.name}});

  std::vector<int> init_ids;
  for (const auto& a : init) init_ids.push_back(pb.facts.intern(a));

  // Ground actions.
  struct PendingDel {
    std::size_t action;
    const Pattern* pattern;
  };
  std::vector<PendingDel> pending;
  for (const auto& r : world.robots) {
    if (!r.available || options.frozen.count(r.name) > 0) continue;
    for (const auto& prim : r.primitives) {
      if (options.only && !calls_of(*options.only, r.name, prim.name)) continue;
      std::vector<std::vector<std::string>> all;
      std::vector<std::string> cur;
      bindings(prim, k, r.name, cur, all);
      for (const auto& values : all) {
        if (options.only && options.only->count(ActionKey{r.name, prim.name, values}) == 0) continue;
        // Preconditions: statics are checked now, fluent disjunctions split the action.
        std::vector<std::vector<Atom>> variants(1);
        bool possible = true;
        for (const auto& disjunction : prim.pre) {
          std::vector<Atom> fluent;
          bool satisfied = false;
          for (const auto& p : disjunction) {
            Atom a = *instantiate(p, r.name, values);
            if (pb.fluent_preds.count(a.pred) > 0) {
              fluent.push_back(a);
            } else if (pb.static_facts.count(a.str()) > 0) {
              satisfied = true;
            }
          }
          if (satisfied) continue;
          if (fluent.empty()) {
            possible = false;
            break;
          }
          std::vector<std::vector<Atom>> next;
          for (const auto& v : variants)
            for (const auto& f : fluent) {
              next.push_back(v);
              next.back().push_back(f);
            }
          variants = std::move(next);
        }
        if (!possible) continue;
        for (const auto& v : variants) {
          GroundAction ga;
          ga.robot = r.name;
          ga.primitive = &prim;
          ga.args = values;
          ga.motion = prim.is_motion();
          for (const auto& a : v) ga.pre.push_back(pb.facts.intern(a));
          for (const auto& p : prim.add) ga.add.push_back(pb.facts.intern(*instantiate(p, r.name, values)));
          pb.actions.push_back(std::move(ga));
          for (const auto& p : prim.del) pending.push_back({pb.actions.size() - 1, &p});
        }
      }
    }
  }

  // Goal conditions (milestones for all clauses but the last).
  for (std::size_t gi = 0; gi < goals.size(); ++gi) {
    std::vector<Condition> conds;
    int previous_done = -1;
    const auto& clauses = goals[gi].clauses;
    for (std::size_t ci = 0; ci < clauses.size(); ++ci) {
      const Clause& c = clauses[ci];
      Condition cond;
      std::vector<std::string> actors;
      if (!c.robot.empty()) actors.push_back(c.robot);
      auto fixed = clause_goal(c, "");
      if (c.robot.empty() && !fixed) {
        for (const auto& r : world.robots)
          if (r.available && options.frozen.count(r.name) == 0 && r.name != kHuman) actors.push_back(r.name);
      }
      if (c.robot.empty() && fixed) actors.push_back("");
      for (const auto& actor : actors) {
        auto atoms = clause_goal(c, actor);
        if (!atoms) continue;
        std::vector<int> alt;
        for (const auto& a : *atoms) alt.push_back(pb.facts.intern(a));
        if (previous_done >= 0) alt.push_back(previous_done);
        cond.alternatives.push_back(alt);
      }
      if (ci + 1 < clauses.size()) {
        int done = pb.facts.intern({"done_", {std::to_string(gi), std::to_string(ci)}});
        for (const auto& alt : cond.alternatives) {
          GroundAction m;
          m.milestone_goal = static_cast<int>(gi);
          m.cost = 0.0;
          m.pre = alt;
          m.add = {done};
          pb.actions.push_back(std::move(m));
        }
        previous_done = done;
      } else {
        if (cond.alternatives.empty() && previous_done >= 0) cond.alternatives.push_back({previous_done});
        conds.push_back(std::move(cond));
      }
    }
    pb.goals.push_back(std::move(conds));
  }

  if (options.human) {
    // The person can make a goal fact true, or put an object where a robot
    // needs it but no robot can bring it (a precondition the robots cannot
    // reach): the ball into the box, and the team carries it from there.
    std::vector<int> wanted;
    for (const auto& conds : pb.goals)
      for (const auto& cond : conds)
        for (const auto& alt : cond.alternatives) wanted.insert(wanted.end(), alt.begin(), alt.end());
    std::vector<char> reachable(pb.facts.size() + 1, 0);
    for (int f : init_ids) reachable[static_cast<std::size_t>(f)] = 1;
    for (bool grew = true; grew;) {
      grew = false;
      for (const auto& ga : pb.actions) {
        if (!std::all_of(ga.pre.begin(), ga.pre.end(), [&](int f) { return reachable[static_cast<std::size_t>(f)] != 0; })) continue;
        for (int f : ga.add) {
          if (reachable[static_cast<std::size_t>(f)] == 0) grew = true;
          reachable[static_cast<std::size_t>(f)] = 1;
        }
      }
    }
    for (const auto& ga : pb.actions)
      for (int f : ga.pre) {
        const Atom& fact = pb.facts.atom(f);
        if (reachable[static_cast<std::size_t>(f)] == 0 && fact.pred == "on" && world.object(fact.args[0]) != nullptr) {
          wanted.push_back(f);
        }
      }
    std::set<int> offered;
    for (int f : wanted) {
      const Atom& fact = pb.facts.atom(f);
      if (fact.pred == "done_" || pb.fluent_preds.count(fact.pred) == 0 || !offered.insert(f).second) continue;
      GroundAction ga;
      ga.robot = kHuman;
      ga.add = {f};
      ga.cost = kHumanActionCost;
      if ((fact.pred == "at" || fact.pred == "on") && fact.args.size() == 2) {
        const auto from = world.position_of(fact.args[0]);
        const auto to = world.position_of(fact.args[1]);
        if (from && to) ga.cost += kHumanCostPerMetre * dist(*from, *to);
      }
      ga.text = human_task_text(fact, world);
      pb.actions.push_back(std::move(ga));
    }
  }

  // Deletes, with wildcards expanded over every fact that exists by now. The
  // facts are indexed by predicate and by each (position, argument): a team
  // grounds O(N^2) at(R, E) facts, and a motion deletes only its own robot's.
  std::map<std::string, std::vector<int>> by_pred;
  std::map<std::tuple<std::string, std::size_t, std::string>, std::vector<int>> by_arg;
  for (std::size_t f = 0; f < pb.facts.size(); ++f) {
    const Atom& atom = pb.facts.atom(static_cast<int>(f));
    by_pred[atom.pred].push_back(static_cast<int>(f));
    for (std::size_t i = 0; i < atom.args.size(); ++i) by_arg[{atom.pred, i, atom.args[i]}].push_back(static_cast<int>(f));
  }
  static const std::vector<int> kNone;
  std::vector<char> wants_deletes;
  if (options.relevant_deletes_only) {
    pb.relevant_deletes_only = true;
    wants_deletes.assign(pb.actions.size(), 0);
    for (int a : relevant_actions(pb)) wants_deletes[static_cast<std::size_t>(a)] = 1;
  }
  for (const auto& pd : pending) {
    if (!wants_deletes.empty() && wants_deletes[pd.action] == 0) continue;
    GroundAction& ga = pb.actions[pd.action];
    const Pattern& pattern = *pd.pattern;
    auto bound = std::find_if(pattern.terms.begin(), pattern.terms.end(),
                              [](const Term& t) { return t.kind != Term::Kind::kWildcard; });
    const std::vector<int>* candidates = &kNone;
    if (bound != pattern.terms.end()) {
      const std::string& value = term_value(*bound, ga.robot, ga.args);
      const auto position = static_cast<std::size_t>(bound - pattern.terms.begin());
      if (auto it = by_arg.find({pattern.pred, position, value}); it != by_arg.end()) candidates = &it->second;
    } else if (auto it = by_pred.find(pattern.pred); it != by_pred.end()) {
      candidates = &it->second;
    }
    for (int id : *candidates)
      if (matches(pattern, ga.robot, ga.args, pb.facts.atom(id)) &&
          std::find(ga.add.begin(), ga.add.end(), id) == ga.add.end())
        ga.del.push_back(id);
  }
  // Two delete patterns of one action can match the same fact: once is enough.
  // (Sorting beats a search of the growing list per fact: a motion deletes
  // at(robot, *) for every entity.)
  for (GroundAction& ga : pb.actions) {
    std::sort(ga.del.begin(), ga.del.end());
    ga.del.erase(std::unique(ga.del.begin(), ga.del.end()), ga.del.end());
  }
  pb.init = State(pb.facts.size());
  for (int id : init_ids) pb.init.set(id);
  return pb;
}

std::string human_task_text(const Atom& fact, const World& world) {
  const auto& a = fact.args;
  auto is_robot = [&](const std::string& name) { return world.robot(name) != nullptr; };
  if (fact.pred == "at" && a.size() == 2) {
    if (is_robot(a[0])) return "bring " + a[0] + " to " + a[1];
    if (world.object(a[1]) != nullptr) return "put " + a[0] + " in " + a[1];
    return "bring " + a[0] + " to " + a[1];
  }
  if (fact.pred == "on" && a.size() == 2) return "put " + a[0] + " on " + a[1];
  if (fact.pred == "holding" && a.size() == 2) return "hand " + a[1] + " to " + a[0];
  if (fact.pred == "sitting" && a.size() == 1) return "help " + a[0] + " sit down";
  if (fact.pred == "standing" && a.size() == 1) return "help " + a[0] + " stand up";
  if (fact.pred == "seen" && a.size() == 2) return "show " + a[1] + " to " + a[0];
  return "make sure " + fact.str() + " holds";
}

}  // namespace comuros::planning
