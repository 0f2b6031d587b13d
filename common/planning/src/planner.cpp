#include "comuros/planning/planner.h"

#include <algorithm>
#include <map>
#include <optional>
#include <set>

#include "comuros/planning/builtin.h"
#include "comuros/planning/command_parser.h"
#include "comuros/planning/diagnosis.h"
#include "comuros/planning/grounding.h"
#include "comuros/planning/heuristic.h"
#include "comuros/planning/partial_order.h"
#include "comuros/planning/references.h"
#include "comuros/planning/search.h"
#include "comuros/planning/standing_orders.h"
#include "comuros/planning/step_builder.h"
#include "comuros/planning/text.h"
#include "comuros/text.h"

namespace comuros::planning {

namespace {

using nlohmann::json;

struct GoalWork {
  std::string id, text;
  bool existing = false;
  std::vector<Clause> clauses;   // without stop clauses
  std::vector<std::string> stop_robots;
  std::string infeasible;        // reason, "" while feasible
  std::vector<StandingOrder> orders;  // standing orders in its text (their clauses are not planned)
};

// Applies a total-order plan to a state (STRIPS: delete, then add).
State apply_plan(const Problem& pb, State state, const std::vector<int>& plan) {
  for (int a : plan) {
    const GroundAction& action = pb.actions[static_cast<std::size_t>(a)];
    for (int f : action.del) state.reset(f);
    for (int f : action.add) state.set(f);
  }
  return state;
}

bool reachable_goal(const Problem& pb, const std::vector<double>& costs, std::size_t g) {
  for (const auto& cond : pb.goals[g]) {
    bool ok = false;
    for (const auto& alt : cond.alternatives) {
      bool all = true;
      for (int f : alt) all = all && costs[static_cast<std::size_t>(f)] != kUnreachable;
      ok = ok || all;
    }
    if (!ok) return false;
  }
  return true;
}

// The words of a text as the command parser sees them (lower case, no punctuation).
std::vector<std::string> words_of(std::string_view text) {
  std::vector<std::string> words;
  for (const Token& t : tokenize(text))
    if (!t.word.empty()) words.push_back(t.word);
  return words;
}

const IntentInfo* match_intent(const World& world) {
  const std::vector<std::string> said = words_of(world.command);
  for (const auto& intent : world.intents)
    for (const auto& phrase : intent.phrases) {
      const std::vector<std::string> words = words_of(phrase);
      if (!words.empty() && std::search(said.begin(), said.end(), words.begin(), words.end()) != said.end()) return &intent;
    }
  return nullptr;
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

}  // namespace

json plan_world(World world, PlanStats* stats) {
  apply_observations(world);
  const bool replan = !world.events.empty();
  const Lexicon lex = world.lexicon();
  std::vector<GoalWork> goals;

  // A known intent of the scenario stands for its command; it may withdraw
  // the newest unfinished goal (whose running robots are stopped).
  std::vector<std::string> cancel_ids;
  std::vector<std::string> cancel_stops;
  std::string intent_note;
  std::string prioritised;  // entity whose goal goes first ("help survivor_3 first")
  if (const IntentInfo* intent = world.command.empty() ? nullptr : match_intent(world)) {
    intent_note = "I take '" + world.command + "' to mean: " + (intent->means.empty() ? "stop that" : intent->means) + ".";
    if (intent->cancels_latest) {
      const GoalInfo* latest = nullptr;
      for (const auto& g : world.goals)
        if (is_active_status(g.status)) latest = &g;
      if (latest != nullptr) {
        cancel_ids.push_back(latest->id);
        intent_note += " Withdrawing goal " + latest->id + " ('" + latest->text + "').";
        for (const auto& r : world.robots) {
          const StepInfo* running = r.current_step.empty() ? nullptr : world.step(r.current_step);
          if (r.busy && running != nullptr && running->goal == latest->id) cancel_stops.push_back(r.name);
        }
      } else {
        intent_note += " There is no unfinished goal to withdraw.";
      }
    }
    world.command = intent->means;
    if (world.command.empty()) {
      std::vector<std::string> stops;
      for (const auto& r : cancel_stops) stops.push_back(r + " stop");
      world.command = join(stops, " and ");
      cancel_stops.clear();
    }
  } else if (auto first = world.command.empty() ? std::nullopt : priority_target(world.command, lex)) {
    // "help survivor_3 first": only when an unfinished goal serves it; the
    // unfinished goals are then replanned with that one at the front.
    for (const auto& g : world.goals) {
      if (!is_active_status(g.status)) continue;
      for (const auto& p : parse_command(g.text, lex, g.assignees.size() == 1 ? g.assignees[0] : ""))
        for (const auto& c : p.clauses)
          if (c.target == *first) prioritised = *first;
    }
    if (!prioritised.empty()) {
      intent_note = "Serving " + prioritised + " first, as asked; the other unfinished work follows.";
      world.command.clear();
    }
  }
  const bool reparse = replan || !prioritised.empty();

  auto add_parsed = [&](GoalWork gw, const std::vector<ParsedGoal>& parsed) {
    for (const auto& p : parsed) {
      if (!p.problem.empty() && gw.infeasible.empty()) {
        gw.infeasible = p.problem;
        // A command for a robot this team does not have: say which robots there are.
        if (comuros::text::starts_with(p.problem, "unknown robot")) {
          std::vector<std::string> names;
          for (const auto& r : world.robots) names.push_back(r.name);
          gw.infeasible += " (the robots here are: " + comuros::text::join(names, ", ") + ")";
        }
      }
      for (const auto& c : p.clauses) {
        if (c.verb == Verb::kStop) {
          if (!c.robot.empty()) gw.stop_robots.push_back(c.robot);
          else
            for (const auto& r : world.robots)
              if (r.busy) gw.stop_robots.push_back(r.name);
        } else if (auto order = standing_order_of(c, gw.id)) {
          gw.orders.push_back(*order);
        } else {
          gw.clauses.push_back(c);
        }
      }
    }
    if (parsed.empty() && gw.infeasible.empty() && gw.orders.empty())
      gw.infeasible = "could not understand '" + gw.text + "'; I understand: " + understood_verbs();
    for (const auto& c : gw.clauses) {
      if (!gw.infeasible.empty()) break;
      const RobotInfo* r = world.robot(c.robot);
      if (!c.robot.empty() && r != nullptr && !r->available) gw.infeasible = c.robot + " is not available";
    }
    goals.push_back(std::move(gw));
  };

  if (reparse) {
    for (const auto& g : world.goals) {
      if (!is_active_status(g.status) || g.given_up) continue;
      if (std::find(cancel_ids.begin(), cancel_ids.end(), g.id) != cancel_ids.end()) continue;
      GoalWork gw;
      gw.id = g.id;
      gw.text = g.text;
      gw.existing = true;
      std::string assignee = g.assignees.size() == 1 ? g.assignees[0] : "";
      // A goal allocated to a robot that is now lost or offline may go to
      // another one; only a robot named in the goal's text still binds it.
      if (const RobotInfo* r = world.robot(assignee); r != nullptr && !r->available) assignee.clear();
      auto parsed = parse_command(g.text, lex, assignee);
      add_parsed(std::move(gw), parsed);
    }
  }
  ResolvedCommand resolved;
  if (!world.command.empty()) {
    resolved = resolve_references(world.command, world);
    world.command = resolved.text;
  }
  if (!world.command.empty() && !resolved.problem.empty()) {
    GoalWork gw;
    gw.id = "new1";
    gw.text = world.command;
    gw.infeasible = resolved.problem;
    goals.push_back(std::move(gw));
  } else if (!world.command.empty()) {
    auto parsed = parse_command(world.command, lex);
    std::size_t k = 0;
    for (std::size_t n = 0; n < parsed.size(); ++n) {
      // A part that is only a standing order ("and quadruped give a kit to each
      // survivor") belongs to the goal before it (the search that finds them):
      // that goal is done when its own work is, the order's instances are goals of their own.
      std::vector<ParsedGoal> parts{parsed[n]};
      std::string text = parsed[n].text;
      auto only_orders = [](const ParsedGoal& p) {
        return p.problem.empty() && !p.clauses.empty() &&
               std::all_of(p.clauses.begin(), p.clauses.end(), [](const Clause& c) { return !c.each_kind.empty(); });
      };
      while (n + 1 < parsed.size() && only_orders(parsed[n + 1]) && !only_orders(parsed[n])) {
        parts.push_back(parsed[++n]);
        text += " and " + parsed[n].text;
      }
      GoalWork gw;
      gw.id = "new" + std::to_string(++k);
      gw.text = text;
      add_parsed(std::move(gw), parts);
    }
    if (parsed.empty()) {
      GoalWork gw;
      gw.id = "new1";
      gw.text = world.command;
      add_parsed(std::move(gw), {});
    }
  }

  // Standing orders (of any goal, finished or not) and what goals already serve:
  // every known recipient nobody serves yet gets a goal of its own.
  std::vector<StandingOrder> orders;
  std::vector<std::string> served, used;
  for (const auto& g : world.goals) {
    for (const auto& p : parse_command(g.text, lex, g.assignees.size() == 1 ? g.assignees[0] : ""))
      for (const auto& c : p.clauses) {
        if (auto order = standing_order_of(c, g.id)) orders.push_back(*order);
        else if (c.verb == Verb::kGive && !c.target.empty()) {
          served.push_back(c.target);
          used.push_back(c.object);
        }
      }
  }
  for (const auto& g : goals) {
    if (g.existing) continue;
    for (const auto& o : g.orders) orders.push_back(o);
    for (const auto& c : g.clauses)
      if (c.verb == Verb::kGive && !c.target.empty()) {
        served.push_back(c.target);
        used.push_back(c.object);
      }
  }
  std::vector<std::string> order_notes;
  std::size_t new_ids = 0;
  for (const auto& g : goals)
    if (!g.existing) ++new_ids;
  for (const auto& order : orders) {
    for (const auto& instance : due_instances(world, order, served, used)) {
      GoalWork gw;
      gw.id = "new" + std::to_string(++new_ids);
      gw.text = instance.text;
      gw.infeasible = instance.problem;
      add_parsed(std::move(gw), parse_command(instance.text, lex));
      order_notes.push_back("New goal for " + instance.target + " (standing order '" + order.object_words +
                            " to each " + order.kind + "'): " + instance.text + ".");
    }
  }

  // A giver serves the recipients of its standing orders one after another:
  // the one asked for first, then the one it is working on, then in the order found.
  std::vector<std::size_t> ordered;
  for (const auto& order : orders) {
    if (order.robot.empty()) continue;
    std::vector<std::size_t> mine;
    for (std::size_t i = 0; i < goals.size(); ++i) {
      const auto& cl = goals[i].clauses;
      const ObjectInfo* target = cl.size() == 1 ? world.object(cl[0].target) : nullptr;
      if (target != nullptr && cl[0].verb == Verb::kGive && cl[0].robot == order.robot && is_of_kind(*target, order.kind) &&
          std::find(ordered.begin(), ordered.end(), i) == ordered.end())
        mine.push_back(i);
    }
    const RobotInfo* giver = world.robot(order.robot);
    const StepInfo* running = giver != nullptr && giver->busy ? world.step(giver->current_step) : nullptr;
    auto rank = [&](std::size_t i) {
      if (!prioritised.empty() && goals[i].clauses[0].target == prioritised) return 0;
      if (running != nullptr && running->goal == goals[i].id) return 1;
      return 2;
    };
    std::stable_sort(mine.begin(), mine.end(), [&](std::size_t a, std::size_t b) { return rank(a) < rank(b); });
    ordered.insert(ordered.end(), mine.begin(), mine.end());
  }

  for (auto& g : goals) {
    if (g.existing) continue;
    for (const auto& r : cancel_stops)
      if (std::find(g.stop_robots.begin(), g.stop_robots.end(), r) == g.stop_robots.end()) g.stop_robots.push_back(r);
    break;  // the first new goal carries the stops
  }

  json out = {{"goals", json::array()}, {"steps", json::array()}, {"message", ""}, {"cancel_goals", cancel_ids}};
  if (goals.empty() && !cancel_ids.empty()) {
    out["message"] = intent_note;
    return out;
  }
  if (goals.empty()) {
    out["message"] = replan ? "Nothing to replan: there are no unfinished goals." : "Nothing to plan: the command is empty.";
    return out;
  }

  // Robots busy with other goals are left alone for a plain command (retry without if needed).
  std::set<std::string> frozen;
  if (!reparse) {
    std::set<std::string> named;
    for (const auto& g : goals) {
      for (const auto& c : g.clauses)
        if (!c.robot.empty()) named.insert(c.robot);
      for (const auto& r : g.stop_robots) named.insert(r);
    }
    for (const auto& r : world.robots)
      if (r.busy && named.count(r.name) == 0) frozen.insert(r.name);
  }

  PlanStats local;
  PlanStats& st = stats != nullptr ? *stats : local;
  struct Attempt {
    Problem problem;
    SearchResult result;
  };
  bool use_humans = false;
  // The problem the reachability check below grounded, for the same goals,
  // frozen robots and humans: the first search takes it instead of grounding
  // it again (grounding is half of a plan for a large team).
  struct Grounded {
    std::vector<std::size_t> which;
    std::set<std::string> frozen;
    bool humans = false;
    Problem problem;
  };
  std::optional<Grounded> checked;
  auto planning_goals = [&](const std::vector<std::size_t>& which) {
    std::vector<PlanningGoal> pg;
    for (auto i : which) pg.push_back({goals[i].clauses});
    return pg;
  };
  auto run = [&](const std::vector<std::size_t>& which, const std::set<std::string>& frz) {
    Attempt a;
    if (checked && checked->which == which && checked->frozen == frz && checked->humans == use_humans) {
      a.problem = std::move(checked->problem);
    } else {
      a.problem = ground(world, planning_goals(which), {frz, use_humans, std::nullopt, /*relevant_deletes_only=*/true});
    }
    checked.reset();
    // Ordered goals are reached one after another (each search keeps the
    // earlier ones), then the rest jointly; otherwise all jointly.
    std::vector<std::size_t> sequence;
    for (auto i : ordered)
      for (std::size_t k = 0; k < which.size(); ++k)
        if (which[k] == i) sequence.push_back(k);
    if (sequence.size() < 2) {
      a.result = search(a.problem, world.node_limit);
    } else {
      Problem part = a.problem;
      std::vector<std::vector<Condition>> kept;
      for (std::size_t n = 0; n <= sequence.size(); ++n) {
        if (n < sequence.size()) kept.push_back(a.problem.goals[sequence[n]]);
        part.goals = n < sequence.size() ? kept : a.problem.goals;
        SearchResult r = search(part, world.node_limit);
        a.result.expanded += r.expanded;
        a.result.generated += r.generated;
        a.result.node_limit_hit = a.result.node_limit_hit || r.node_limit_hit;
        a.result.solved = r.solved;
        if (!r.solved) break;
        a.result.plan.insert(a.result.plan.end(), r.plan.begin(), r.plan.end());
        part.init = apply_plan(a.problem, part.init, r.plan);
      }
    }
    st.expanded += a.result.expanded;
    st.actions = a.problem.actions.size();
    st.facts = a.problem.facts.size();
    st.node_limit_hit = st.node_limit_hit || a.result.node_limit_hit;
    return a;
  };
  auto feasible = [&]() {
    std::vector<std::size_t> v;
    for (std::size_t i = 0; i < goals.size(); ++i)
      if (goals[i].infeasible.empty()) v.push_back(i);
    return v;
  };

  // Relaxed reachability: cheap, and gives the reasons.
  for (int pass = 0; pass < 3; ++pass) {
    auto which = feasible();
    Problem pb = ground(world, planning_goals(which), {frozen, use_humans, std::nullopt, /*relevant_deletes_only=*/true});
    RelaxedHeuristic h(pb);
    std::vector<double> costs = h.fact_costs(pb.init);
    bool all = true;
    for (std::size_t k = 0; k < which.size(); ++k) all = all && reachable_goal(pb, costs, k);
    if (!all && !frozen.empty()) {
      frozen.clear();
      continue;
    }
    if (!all && world.humans && !use_humans) {
      // No robot can: a person may (the search still prefers robots wherever they can).
      use_humans = true;
      RobotInfo person;
      person.name = kHuman;
      person.type = kHuman;
      world.robots.push_back(std::move(person));
      continue;
    }
    for (std::size_t k = 0; k < which.size(); ++k)
      if (!reachable_goal(pb, costs, k)) {
        std::string why = explain_unreachable(world, pb, costs, goals[which[k]].clauses);
        goals[which[k]].infeasible = why.empty() ? "no sequence of actions achieves it from the current state" : why;
      }
    checked = Grounded{which, frozen, use_humans, std::move(pb)};
    break;
  }

  auto which = feasible();
  Attempt best = run(which, frozen);
  if (!best.result.solved && !frozen.empty()) {
    frozen.clear();
    best = run(which, frozen);
  }
  if (!best.result.solved) {
    auto why_failed = [&](const SearchResult& r) {
      return r.node_limit_hit ? "no plan found within the search limit of " + std::to_string(world.node_limit) + " nodes"
                              : std::string("no sequence of actions achieves it from the current state");
    };
    if (which.size() > 1) {
      std::vector<std::size_t> ok;
      for (auto i : which) {
        Attempt alone = run({i}, frozen);
        if (alone.result.solved) ok.push_back(i);
        else goals[i].infeasible = why_failed(alone.result);
      }
      if (!ok.empty()) best = run(ok, frozen);
      if (!ok.empty() && !best.result.solved)
        for (auto i : ok) goals[i].infeasible = "the goals cannot all be achieved together (" + why_failed(best.result) + ")";
      which = ok;
    } else {
      for (auto i : which) goals[i].infeasible = why_failed(best.result);
    }
    which = feasible();
  }

  // Steps.
  BuiltPlan built;
  if (!which.empty() && best.result.solved) {
    PartialOrder po = deorder(best.problem, best.result.plan);
    std::vector<StepGoal> sg;
    std::map<std::string, int> stops;
    for (std::size_t k = 0; k < which.size(); ++k) {
      // Only work that was started is resumed; a goal none of whose steps ran yet starts afresh.
      bool started = false;
      for (const auto& step : world.steps)
        started = started || (step.goal == goals[which[k]].id && step.status != "PENDING" && step.status != "SUPERSEDED" &&
                              step.status != "CANCELLED" && !step.status.empty());
      const bool has_steps = std::any_of(world.steps.begin(), world.steps.end(),
                                         [&](const StepInfo& step) { return step.goal == goals[which[k]].id; });
      sg.push_back({goals[which[k]].id, goals[which[k]].existing && (started || !has_steps)});
      for (const auto& r : goals[which[k]].stop_robots) stops.emplace(r, static_cast<int>(k));
    }
    built = build_steps(world, best.problem, best.result.plan, po, sg, stops);
  }

  std::map<std::size_t, std::size_t> slot;  // goal index -> position in `which`
  for (std::size_t k = 0; k < which.size(); ++k) slot[which[k]] = k;
  std::vector<std::string> sentences;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    json g = {{"id", goals[i].id}, {"text", goals[i].text}, {"steps", json::array()}};
    auto it = slot.find(i);
    if (it == slot.end() || built.goal_steps.size() <= it->second) {
      g["classification"] = "infeasible";
      g["reason"] = goals[i].infeasible;
      sentences.push_back("Cannot do '" + goals[i].text + "': " + goals[i].infeasible + ".");
    } else {
      g["classification"] = built.classification[it->second];
      g["reason"] = built.notes[it->second];
      if (goals[i].clauses.empty() && !goals[i].orders.empty()) {
        const StandingOrder& o = goals[i].orders.front();
        g["reason"] = "standing order: each " + o.kind + " the team finds gets a " + o.object_words +
                      " (a goal of its own, in the order found)";
      }
      for (const auto& s : built.goal_steps[it->second]) g["steps"].push_back(s);
    }
    out["goals"].push_back(g);
  }
  std::map<std::string, std::vector<std::string>> per_robot;
  std::vector<std::string> robot_order;
  // A team's step goes to all its members (one coordinated step); a stop names one
  // robot, so a team's stop becomes one stop per member, and whatever waited for
  // it waits for all of them.
  std::map<std::string, std::vector<std::string>> expanded;  // team stop id -> member stop ids
  std::set<std::string> team_goals;
  for (const auto& s : built.steps) {
    const RobotInfo* actor = world.robot(s.robot);
    const bool team = actor != nullptr && actor->is_team();
    const std::string goal_id =
        s.goal >= 0 && static_cast<std::size_t>(s.goal) < which.size() ? goals[which[static_cast<std::size_t>(s.goal)]].id : "";
    std::vector<std::string> depends;
    for (const auto& d : s.depends_on) {
      auto e = expanded.find(d);
      if (e == expanded.end()) depends.push_back(d);
      else depends.insert(depends.end(), e->second.begin(), e->second.end());
    }
    auto emit = [&](const std::string& id, const std::vector<std::string>& assignees) {
      out["steps"].push_back({{"id", id}, {"kind", s.robot == kHuman ? std::string("human") : s.kind},
                              {"assignees", assignees}, {"task", s.task}, {"depends_on", depends},
                              {"resumes", s.resumes}, {"goal", goal_id}});
    };
    if (team && s.kind == "stop") {
      for (const auto& member : actor->members) {
        expanded[s.id].push_back(s.id + "-" + member);
        emit(s.id + "-" + member, {member});
      }
    } else {
      emit(s.id, team ? actor->members : std::vector<std::string>{s.robot});
      if (team && s.kind != "stop") team_goals.insert(goal_id);
    }
    if (per_robot.count(s.robot) == 0) robot_order.push_back(s.robot);
    per_robot[s.robot].push_back(s.task);
  }
  for (auto& g : out["goals"]) {
    if (team_goals.count(g["id"].get<std::string>()) > 0 && g["classification"] != "infeasible") {
      g["classification"] = "coordinated";
    }
  }
  std::string summary;
  if (!built.steps.empty()) {
    std::vector<std::string> parts;
    for (const auto& r : robot_order) parts.push_back(r + ": " + join(per_robot[r], "; "));
    std::vector<std::string> ids;
    for (const auto& e : world.events) ids.push_back(e.id.empty() ? "an event" : e.id);
    summary = (replan ? "Replanned after " + join(ids, ", ") + " (" : "Plan (") + std::to_string(built.steps.size()) +
              (built.steps.size() == 1 ? " step) - " : " steps) - ") + join(parts, " | ") + ".";
  } else if (!which.empty()) {
    summary = replan ? "No change needed: the current tasks continue." : "Nothing to do: the goal already holds.";
  }
  if (!summary.empty()) sentences.insert(sentences.begin(), summary);
  sentences.insert(sentences.begin(), order_notes.begin(), order_notes.end());
  if (!resolved.note.empty()) sentences.insert(sentences.begin(), resolved.note);
  if (!intent_note.empty()) sentences.insert(sentences.begin(), intent_note);
  out["message"] = join(sentences, " ");
  return out;
}

Expected<nlohmann::json> builtin_plan(const nlohmann::json& context) {
  auto world = load_world(context, true);
  if (!world) return world.error();
  return plan_world(std::move(*world));
}

}  // namespace comuros::planning
