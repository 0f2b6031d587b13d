#include "comuros/planning/plan_check.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "comuros/planning/command_parser.h"
#include "comuros/planning/facts.h"
#include "comuros/planning/grounding.h"
#include "comuros/planning/verbs.h"

namespace comuros::planning {

namespace {

std::string num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// Dependency order, ties by position; steps in a cycle keep their position at the end.
std::vector<std::size_t> order_of(const std::vector<CheckStep>& steps) {
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < steps.size(); ++i) index.emplace(steps[i].id, i);
  std::vector<char> done(steps.size(), 0);
  std::vector<std::size_t> order;
  bool progress = true;
  while (order.size() < steps.size() && progress) {
    progress = false;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      if (done[i]) continue;
      bool ready = true;
      for (const auto& d : steps[i].depends_on) {
        auto it = index.find(d);
        if (it != index.end() && it->second != i && !done[it->second]) ready = false;
      }
      if (!ready) continue;
      done[i] = 1;
      order.push_back(i);
      progress = true;
      break;  // restart: earlier steps that just became ready go first
    }
  }
  for (std::size_t i = 0; i < steps.size(); ++i)
    if (!done[i]) order.push_back(i);
  return order;
}

class Simulator {
 public:
  // `calls`: every call the steps will run (only those are grounded).
  Simulator(const World& world, const std::vector<PlanningGoal>& goals, std::set<ActionKey> calls)
      : world_(world), problem_(ground(world, goals, only(std::move(calls)))), state_(problem_.init) {}

  // Runs one call; "" when it worked, else why not.
  // `applied` is false when the call does not exist at all (its effects are unknown).
  std::string run(const RobotInfo& robot, const Clause& clause, bool& applied) {
    applied = true;
    auto call = call_for_clause(clause, robot.name, robot.primitives);
    if (!call) {
      applied = false;
      return robot.name + " has no primitive for '" + render(clause) + "' (it is a " +
             (robot.type.empty() ? std::string("robot") : robot.type) + "; choose a robot that can)";
    }
    std::vector<const GroundAction*> candidates;
    for (const auto& action : problem_.actions) {
      if (action.milestone_goal < 0 && action.robot == robot.name && action.primitive == call->primitive &&
          action.args == call->values)
        candidates.push_back(&action);
    }
    if (candidates.empty()) {
      applied = false;
      return static_failure(robot, *call);
    }
    const GroundAction* best = nullptr;
    std::vector<int> best_missing;
    for (const GroundAction* action : candidates) {
      std::vector<int> missing;
      for (int f : action->pre)
        if (!state_.test(f)) missing.push_back(f);
      if (missing.empty()) {
        apply(*action);
        return "";
      }
      if (best == nullptr || missing.size() < best_missing.size()) {
        best = action;
        best_missing = missing;
      }
    }
    std::vector<std::string> why;
    for (int f : best_missing) why.push_back(explain_missing(robot, *call, problem_.facts.atom(f)));
    apply(*best);  // as if the missing conditions were fixed, so later steps are judged on their own
    std::string text = robot.name + " cannot " + render(clause) + " at this point: ";
    for (std::size_t i = 0; i < why.size(); ++i) text += (i ? "; " : "") + why[i];
    return text;
  }

 private:
  void apply(const GroundAction& action) {
    for (int f : action.del) state_.reset(f);
    for (int f : action.add) state_.set(f);
  }

  double mass(const std::string& object) const {
    const ObjectInfo* o = world_.object(object);
    return o != nullptr ? o->mass_kg.value_or(0.0) : 0.0;
  }

  std::string static_failure(const RobotInfo& robot, const Call& call) const {
    const PrimitiveSchema& prim = *call.primitive;
    std::vector<std::string> why;
    for (const auto& disjunction : prim.pre) {
      bool satisfied = false;
      bool fluent = false;
      std::vector<Atom> atoms;
      for (const auto& p : disjunction) {
        Atom a = *instantiate(p, robot.name, call.values);
        if (problem_.fluent_preds.count(a.pred) > 0) fluent = true;
        else if (problem_.static_facts.count(a.str()) > 0) satisfied = true;
        atoms.push_back(a);
      }
      if (satisfied || fluent) continue;
      const Atom& a = atoms.front();
      if (a.pred == "can_lift" && a.args.size() == 2) {
        const RobotInfo* lifter = world_.robot(a.args[0]);
        const double payload = lifter != nullptr ? lifter->number("payload_kg", 0.0) : 0.0;
        why.push_back(a.args[1] + " weighs " + num(mass(a.args[1])) + " kg, more than " + a.args[0] +
                      "'s payload of " + num(payload) + " kg (payload exceeded)");
      } else if (a.pred.rfind("has_", 0) == 0 && a.args.size() == 1) {
        why.push_back(a.args[0] + " has no " + a.pred.substr(4));
      } else if (a.pred == "place" || a.pred == "robot" || a.pred == "object" || a.pred == "point") {
        why.push_back(a.args.empty() ? a.str() : a.args[0] + " is not a " + a.pred);
      } else {
        why.push_back("needs " + a.str());
      }
    }
    if (why.empty()) why.push_back("no such action in the model");
    std::string text = robot.name + " cannot " + prim.name + "(";
    for (std::size_t i = 0; i < call.values.size(); ++i) text += (i ? ", " : "") + call.values[i];
    text += "): ";
    for (std::size_t i = 0; i < why.size(); ++i) text += (i ? "; " : "") + why[i];
    return text;
  }

  std::string explain_missing(const RobotInfo& robot, const Call& call, const Atom& fact) const {
    const auto& args = fact.args;
    if (fact.pred == "sitting" && args.size() == 1) {
      const RobotInfo* target = world_.robot(args[0]);
      if (target != nullptr && args[0] != robot.name) {
        const double reach = robot.number("arm_max_height_m", -1.0);
        const double standing = target->number("carrier_height_standing_m", -1.0);
        std::string text = args[0] + " must be sitting";
        if (reach >= 0 && standing >= 0) {
          text += " (" + robot.name + "'s arm reaches " + num(reach) + " m high; " + args[0] + "'s carrier is " +
                  num(standing) + " m high while standing)";
        }
        return text + ": add a 'sit' step for " + args[0] + " before this one";
      }
      return args[0] + " must be sitting first";
    }
    if (fact.pred == "standing" && args.size() == 1) return args[0] + " is sitting: it must stand up first";
    if (fact.pred == "at" && args.size() == 2 && args[0] == robot.name) {
      std::string text = robot.name + " is not at " + args[1];
      const double reach = robot.number("arm_reach_m", -1.0);
      if (call.primitive->name != "go_to" && reach >= 0) text += " (its arm reaches only " + num(reach) + " m)";
      return text + ": go to " + args[1] + " first";
    }
    if (fact.pred == "holding" && args.size() == 2) return args[0] + " is not holding " + args[1] + ": pick it first";
    if (fact.pred == "hand_empty" && args.size() == 1) return args[0] + "'s gripper is not empty";
    if (fact.pred == "on_floor" && args.size() == 1) return args[0] + " is not on the floor";
    if (fact.pred == "on" && args.size() == 2) return args[0] + " is not on " + args[1];
    if (fact.pred == "seen" && args.size() == 2) return args[0] + " has not found " + args[1] + " yet";
    return "needs " + fact.str() + ", which does not hold then";
  }

  static GroundingOptions only(std::set<ActionKey> calls) {
    GroundingOptions options;
    options.only = std::move(calls);
    return options;
  }

  const World& world_;
  Problem problem_;
  State state_;
};

}  // namespace

std::vector<StepCheck> simulate_steps(World world, const std::vector<CheckStep>& steps) {
  apply_observations(world);
  const Lexicon lexicon = world.lexicon();
  struct Parsed {
    std::vector<Clause> clauses;
    std::string problem;
  };
  std::vector<Parsed> parsed(steps.size());
  std::vector<PlanningGoal> goals;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const CheckStep& step = steps[i];
    if (step.kind != "task" || step.assignees.size() != 1) continue;
    const std::string& robot = step.assignees.front();
    for (const ParsedGoal& goal : parse_command(step.task, lexicon, robot)) {
      if (!goal.problem.empty() && parsed[i].problem.empty()) parsed[i].problem = goal.problem;
      for (const Clause& clause : goal.clauses) parsed[i].clauses.push_back(clause);
    }
    if (parsed[i].clauses.empty() && parsed[i].problem.empty()) parsed[i].problem = "no action in the text";
    if (parsed[i].problem.empty()) goals.push_back({parsed[i].clauses});
  }
  std::set<ActionKey> calls;  // what the steps below can run
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (!parsed[i].problem.empty() || steps[i].assignees.size() != 1) continue;
    const RobotInfo* robot = world.robot(steps[i].assignees.front());
    if (robot == nullptr) continue;
    for (const Clause& clause : parsed[i].clauses) {
      if (auto call = call_for_clause(clause, robot->name, robot->primitives)) {
        calls.insert({robot->name, call->primitive->name, call->values});
      }
    }
  }
  Simulator simulator(world, goals, std::move(calls));

  std::vector<StepCheck> out(steps.size());
  bool uncertain = false;
  for (std::size_t i : order_of(steps)) {
    const CheckStep& step = steps[i];
    StepCheck& check = out[i];
    check.step = step.id;
    if (step.kind == "stop") continue;
    if (step.kind == "human") {
      check.outcome = StepCheck::Outcome::kUnchecked;
      check.problems.push_back("a human step: its effects are not in the symbolic model");
      uncertain = true;
      continue;
    }
    if (step.assignees.size() != 1) {
      check.outcome = StepCheck::Outcome::kUnchecked;
      check.problems.push_back("a team step: coordinated actions are not in the symbolic model");
      uncertain = true;
      continue;
    }
    const RobotInfo* robot = world.robot(step.assignees.front());
    if (robot == nullptr) continue;  // unknown names are reported by the plan reader
    if (!parsed[i].problem.empty()) {
      check.outcome = StepCheck::Outcome::kUnchecked;
      check.problems.push_back("its text cannot be turned into primitive calls (" + parsed[i].problem + ")");
      uncertain = true;
      continue;
    }
    for (const Clause& clause : parsed[i].clauses) {
      if (clause.verb == Verb::kStop) continue;
      if (!clause.robot.empty() && clause.robot != robot->name) {
        check.outcome = StepCheck::Outcome::kFailed;
        check.problems.push_back("it is assigned to " + robot->name + " but its text has " + clause.robot + " do '" +
                                 clause.text + "'");
        break;
      }
      bool applied = true;
      std::string failure = simulator.run(*robot, clause, applied);
      if (!failure.empty()) {
        check.outcome = uncertain ? StepCheck::Outcome::kUnchecked : StepCheck::Outcome::kFailed;
        check.problems.push_back(uncertain ? "cannot be confirmed (an earlier step could not be checked): " + failure
                                           : failure);
        if (!applied) uncertain = true;  // its effects are unknown from here on
        break;
      }
    }
  }
  return out;
}

}  // namespace comuros::planning
