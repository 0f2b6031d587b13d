#include "comuros/planning/step_builder.h"

#include <algorithm>
#include <map>
#include <set>

#include "comuros/planning/command_parser.h"
#include "comuros/planning/verbs.h"

namespace comuros::planning {

namespace {

struct Unit {
  std::vector<int> actions;
  bool resume = false;
  int resumes_goal = -1;
};

std::string join(const std::vector<std::string>& parts, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < parts.size(); ++i) s += (i ? sep : "") + parts[i];
  return s;
}

}  // namespace

std::string action_text(const GroundAction& a) {
  if (a.primitive == nullptr) return a.text.empty() ? a.label() : a.text;
  if (auto c = clause_of_call(*a.primitive, a.robot, a.args)) return render(*c);
  std::string s = a.primitive->name;
  for (const auto& v : a.args) s += " " + v;
  return s;
}

BuiltPlan build_steps(const World& world, const Problem& pb, const std::vector<int>& plan, const PartialOrder& po,
                      const std::vector<StepGoal>& goals, const std::map<std::string, int>& explicit_stops) {
  const int n = static_cast<int>(plan.size());
  auto act = [&](int pos) -> const GroundAction& { return pb.actions[static_cast<std::size_t>(plan[static_cast<std::size_t>(pos)])]; };
  auto prec = [&](int j, int i) { return po.precedes[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)] != 0; };

  // Which goal each completing action resumes, and which goals each action serves.
  std::vector<int> resumes(static_cast<std::size_t>(n), -1);
  for (std::size_t g = 0; g < goals.size() && g < po.completing.size(); ++g)
    if (goals[g].existing && po.completing[g] >= 0 && resumes[static_cast<std::size_t>(po.completing[g])] < 0)
      resumes[static_cast<std::size_t>(po.completing[g])] = static_cast<int>(g);
  std::vector<std::set<int>> serves(static_cast<std::size_t>(n));
  for (std::size_t g = 0; g < po.support.size(); ++g)
    for (int p : po.support[g]) serves[static_cast<std::size_t>(p)].insert(static_cast<int>(g));

  // Robot chains in the order of context.robots.
  std::vector<std::string> robots;
  for (const auto& r : world.robots) robots.push_back(r.name);
  std::map<std::string, std::vector<int>> chain;
  for (int i = 0; i < n; ++i)
    if (act(i).milestone_goal < 0) chain[act(i).robot].push_back(i);

  // A busy robot whose new work is exactly its current step keeps going: no steps.
  // One whose new work begins with its current step keeps going too, and gets
  // steps only for what follows (`kept`: the actions its current step performs).
  std::set<std::string> skipped;
  std::map<std::string, std::vector<int>> kept;
  for (const auto& r : world.robots) {
    auto it = chain.find(r.name);
    if (!r.busy || it == chain.end() || explicit_stops.count(r.name) > 0) continue;
    const StepInfo* current = world.step(r.current_step);
    if (current == nullptr) continue;
    std::vector<std::string> now, next;
    for (const auto& g : parse_command(current->task, world.lexicon(), r.name))
      for (auto c : g.clauses) {
        c.resume = false;
        c.robot = r.name;
        now.push_back(render(c));
      }
    for (int p : it->second) next.push_back(action_text(act(p)));
    const bool prefix = !now.empty() && now.size() < next.size() && std::equal(now.begin(), now.end(), next.begin());
    if (now != next && !prefix) continue;
    const std::vector<int> current_part(it->second.begin(), it->second.begin() + static_cast<long>(now.size()));
    bool needed = false;  // does another robot wait for these actions?
    for (int p : current_part)
      for (int q = 0; q < n; ++q)
        if (act(q).milestone_goal < 0 && act(q).robot != r.name && prec(p, q)) needed = true;
    if (needed) continue;
    if (!prefix) {
      skipped.insert(r.name);
    } else {
      kept[r.name] = current_part;
      it->second.erase(it->second.begin(), it->second.begin() + static_cast<long>(now.size()));
    }
  }

  auto build = [&](bool fine) {
    BuiltPlan out;
    std::vector<BuiltStep> steps;
    std::vector<int> step_of(static_cast<std::size_t>(n), -1);
    std::map<std::string, int> stop_of;
    // Stop steps first.
    for (const auto& r : world.robots) {
      bool has_work = chain.count(r.name) > 0 && skipped.count(r.name) == 0;
      if ((r.busy && has_work && kept.count(r.name) == 0) || explicit_stops.count(r.name) > 0) {
        BuiltStep s;
        s.kind = "stop";
        s.robot = r.name;
        s.task = "stop";
        if (auto e = explicit_stops.find(r.name); e != explicit_stops.end()) s.goal = e->second;
        stop_of[r.name] = static_cast<int>(steps.size());
        steps.push_back(s);
      }
    }
    for (const auto& name : robots) {
      auto it = chain.find(name);
      if (it == chain.end() || skipped.count(name) > 0) continue;
      const auto& ch = it->second;
      // Units: motions attach to the next action; a resuming action stands alone.
      std::vector<Unit> units;
      std::vector<int> pending;
      for (int p : ch) {
        int rg = resumes[static_cast<std::size_t>(p)];
        if (rg >= 0) {
          if (!pending.empty()) units.push_back({pending, false, -1});
          pending.clear();
          units.push_back({{p}, true, rg});
        } else if (act(p).motion && !fine) {
          pending.push_back(p);
        } else {
          pending.push_back(p);
          units.push_back({pending, false, -1});
          pending.clear();
        }
      }
      if (!pending.empty()) units.push_back({pending, false, -1});
      // External dependencies not already implied by the robot's previous action.
      auto external = [&](int i) {
        auto pos = std::find(ch.begin(), ch.end(), i);
        int prev = pos == ch.begin() ? -1 : *(pos - 1);
        for (int j = 0; j < n; ++j) {
          if (!prec(j, i) || act(j).milestone_goal >= 0 || act(j).robot == name) continue;
          if (prev >= 0 && prec(j, prev)) continue;
          return true;
        }
        return false;
      };
      int current = -1;
      for (const auto& u : units) {
        bool ext = false;
        for (int p : u.actions) ext = ext || external(p);
        // Work for another goal is a step of its own (one delivery per step).
        const bool same_goals =
            current >= 0 && !steps[static_cast<std::size_t>(current)].actions.empty() &&
            serves[static_cast<std::size_t>(steps[static_cast<std::size_t>(current)].actions.back())] ==
                serves[static_cast<std::size_t>(u.actions.back())];
        bool merge = !fine && current >= 0 && !u.resume && steps[static_cast<std::size_t>(current)].resumes.empty() && !ext &&
                     same_goals;
        if (!merge) {
          BuiltStep s;
          s.kind = "task";
          s.robot = name;
          if (u.resume) s.resumes = goals[static_cast<std::size_t>(u.resumes_goal)].id;
          steps.push_back(s);
          current = static_cast<int>(steps.size() - 1);
        }
        for (int p : u.actions) {
          steps[static_cast<std::size_t>(current)].actions.push_back(p);
          step_of[static_cast<std::size_t>(p)] = current;
        }
      }
    }
    // Dependencies between steps.
    const std::size_t m = steps.size();
    std::vector<std::set<int>> dep(m);
    for (std::size_t s = 0; s < m; ++s) {
      for (int i : steps[s].actions)
        for (int j = 0; j < n; ++j)
          if (prec(j, i) && step_of[static_cast<std::size_t>(j)] >= 0 && step_of[static_cast<std::size_t>(j)] != static_cast<int>(s))
            dep[s].insert(step_of[static_cast<std::size_t>(j)]);
      if (steps[s].kind == "task")
        if (auto st = stop_of.find(steps[s].robot); st != stop_of.end()) dep[s].insert(st->second);
    }
    // Topological order: stops first, then by first action position.
    std::vector<int> topo, indeg(m, 0);
    for (std::size_t s = 0; s < m; ++s) indeg[s] = static_cast<int>(dep[s].size());
    std::vector<char> placed(m, 0);
    auto key = [&](std::size_t s) { return steps[s].kind == "stop" ? -1 : steps[s].actions.front(); };
    for (std::size_t round = 0; round < m; ++round) {
      int best = -1;
      for (std::size_t s = 0; s < m; ++s)
        if (!placed[s] && indeg[s] == 0 && (best < 0 || key(s) < key(static_cast<std::size_t>(best)) ||
                                            (key(s) == key(static_cast<std::size_t>(best)) && s < static_cast<std::size_t>(best))))
          best = static_cast<int>(s);
      if (best < 0) return std::optional<BuiltPlan>();  // cycle
      placed[static_cast<std::size_t>(best)] = 1;
      topo.push_back(best);
      for (std::size_t s = 0; s < m; ++s)
        if (dep[s].count(best)) --indeg[s];
    }
    // Transitive reduction.
    std::vector<std::vector<char>> reach(m, std::vector<char>(m, 0));  // reach[a][b]: a before b
    for (int s : topo)
      for (int d : dep[static_cast<std::size_t>(s)]) {
        reach[static_cast<std::size_t>(d)][static_cast<std::size_t>(s)] = 1;
        for (std::size_t k = 0; k < m; ++k)
          if (reach[k][static_cast<std::size_t>(d)]) reach[k][static_cast<std::size_t>(s)] = 1;
      }
    std::vector<std::string> ids(m);
    for (std::size_t k = 0; k < topo.size(); ++k) ids[static_cast<std::size_t>(topo[k])] = "s" + std::to_string(k + 1);
    for (std::size_t s = 0; s < m; ++s) {
      std::vector<int> keep;
      for (int d : dep[s]) {
        bool implied = false;
        for (int e : dep[s])
          if (e != d && reach[static_cast<std::size_t>(d)][static_cast<std::size_t>(e)]) implied = true;
        if (!implied) keep.push_back(d);
      }
      std::sort(keep.begin(), keep.end(), [&](int a, int b) {
        return std::find(topo.begin(), topo.end(), a) < std::find(topo.begin(), topo.end(), b);
      });
      for (int d : keep) steps[s].depends_on.push_back(ids[static_cast<std::size_t>(d)]);
      steps[s].id = ids[s];
      if (steps[s].kind == "task") {
        std::vector<std::string> parts;
        for (int p : steps[s].actions) parts.push_back(action_text(act(p)));
        steps[s].task = (steps[s].resumes.empty() ? "" : "resume ") + join(parts, ", then ");
        std::set<int> gs;
        for (int p : steps[s].actions) gs.insert(serves[static_cast<std::size_t>(p)].begin(), serves[static_cast<std::size_t>(p)].end());
        if (!steps[s].resumes.empty()) {
          steps[s].goal = resumes[static_cast<std::size_t>(steps[s].actions.back())];
        } else if (!gs.empty()) {
          steps[s].goal = *gs.begin();
        }
      }
    }
    // Goals of stop steps: the goal of the robot's first task step.
    for (int s : topo) {
      auto& st = steps[static_cast<std::size_t>(s)];
      if (st.kind != "stop" || st.goal >= 0) continue;
      for (int t : topo)
        if (steps[static_cast<std::size_t>(t)].robot == st.robot && steps[static_cast<std::size_t>(t)].kind == "task") {
          st.goal = steps[static_cast<std::size_t>(t)].goal;
          break;
        }
    }
    // Per-goal step lists and classification.
    out.goal_steps.resize(goals.size());
    out.classification.assign(goals.size(), "independent");
    out.notes.assign(goals.size(), "");
    for (std::size_t g = 0; g < goals.size(); ++g) {
      std::set<int> mine;
      std::set<std::string> robots_of_goal;
      for (std::size_t s = 0; s < m; ++s) {
        bool serves_goal = steps[s].goal == static_cast<int>(g);
        for (int p : steps[s].actions) serves_goal = serves_goal || serves[static_cast<std::size_t>(p)].count(static_cast<int>(g)) > 0;
        if (serves_goal) {
          mine.insert(static_cast<int>(s));
          robots_of_goal.insert(steps[s].robot);
        }
      }
      for (std::size_t s = 0; s < m; ++s)
        if (steps[s].kind == "stop" && robots_of_goal.count(steps[s].robot)) mine.insert(static_cast<int>(s));
      std::set<std::string> involved;
      for (int s : mine) {
        involved.insert(steps[static_cast<std::size_t>(s)].robot);
        for (std::size_t k = 0; k < m; ++k)
          if (reach[k][static_cast<std::size_t>(s)]) involved.insert(steps[k].robot);
      }
      if (involved.size() > 1) out.classification[g] = "sequential";
      for (int s : topo)
        if (mine.count(s)) out.goal_steps[g].push_back(ids[static_cast<std::size_t>(s)]);
    }
    for (int s : topo) out.steps.push_back(steps[static_cast<std::size_t>(s)]);
    return std::optional<BuiltPlan>(out);
  };

  auto built = build(false);
  if (!built) built = build(true);  // grouping made a cycle: one action per step
  BuiltPlan out = built ? *built : BuiltPlan{};
  out.goal_steps.resize(goals.size());
  out.classification.resize(goals.size(), "independent");
  out.notes.resize(goals.size());
  for (std::size_t g = 0; g < goals.size(); ++g) {
    if (!out.goal_steps[g].empty()) continue;
    bool continues = false;
    auto continued = [&](const std::string& robot) -> const std::vector<int>& {
      static const std::vector<int> none;
      if (skipped.count(robot)) return chain[robot];
      auto k = kept.find(robot);
      return k != kept.end() ? k->second : none;
    };
    for (const auto& r : world.robots)
      for (int p : continued(r.name))
        if (serves[static_cast<std::size_t>(p)].count(static_cast<int>(g))) continues = true;
    std::string note = continues ? "no change: the robot continues its current step" : "already satisfied";
    for (const auto& r : world.robots)
      if (continues && !r.current_step.empty())
        for (int p : continued(r.name))
          if (serves[static_cast<std::size_t>(p)].count(static_cast<int>(g)))
            note = "no change: " + r.name + " continues step " + r.current_step;
    out.notes[g] = note;
  }
  return out;
}

}  // namespace comuros::planning
