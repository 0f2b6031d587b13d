#include "comuros/evaluation/metrics.h"

#include <algorithm>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include "comuros/text.h"

namespace comuros::evaluation {

using nlohmann::json;

namespace {

using Pair = std::pair<std::string, std::string>;  // (robot, task)

// A one-to-one filling of a step's slots by the predicted assignees, or
// nothing. Slots are few (teams of 2-4), so trying every order is cheap.
std::optional<std::vector<std::string>> fill_slots(const TruthStep& step, const std::vector<std::string>& assignees) {
  if (assignees.size() != step.slots.size()) return std::nullopt;
  std::vector<size_t> order(assignees.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  do {
    bool fits = true;
    for (size_t slot = 0; slot < order.size() && fits; ++slot) {
      const auto& names = step.slots[slot];
      fits = std::find(names.begin(), names.end(), assignees[order[slot]]) != names.end();
    }
    if (fits) {
      std::vector<std::string> filled;
      for (size_t slot = 0; slot < order.size(); ++slot) filled.push_back(assignees[order[slot]]);
      return filled;
    }
  } while (std::next_permutation(order.begin(), order.end()));
  return std::nullopt;
}

bool kind_and_text_match(const TruthStep& truth, const PredictedStep& step) {
  if (truth.kind != step.kind) return false;
  if (truth.kind == "stop") return true;
  return text_matches(truth.match, step.task);
}

struct Cover {
  int step = -1;     // index of the predicted step covering the truth step
  bool full = false;  // with the right assignees
  std::vector<std::string> robots;  // the robot per slot (for the pairs)
};

struct Evaluation {
  bool ta = false;
  bool order = false;
  double iou = 0.0;
  std::vector<std::string> notes;
};

std::string describe(const PredictedStep& step) {
  return step.id + " (" + text::join(step.assignees, "+") + ": " + (step.kind == "stop" ? std::string("STOP") : step.task) + ")";
}

// Does predicted step `from` come after `to` (its transitive dependencies)?
bool depends(const PredictedPlan& plan, size_t from, size_t to) {
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < plan.steps.size(); ++i) index[plan.steps[i].id] = i;
  std::set<size_t> seen;
  std::vector<size_t> open{from};
  while (!open.empty()) {
    const size_t at = open.back();
    open.pop_back();
    for (const std::string& dep : plan.steps[at].depends_on) {
      auto found = index.find(dep);
      if (found == index.end() || !seen.insert(found->second).second) continue;
      if (found->second == to) return true;
      open.push_back(found->second);
    }
  }
  return false;
}

Evaluation evaluate(const TruthPlan& truth, const PredictedPlan& plan) {
  Evaluation out;
  std::map<std::string, Cover> covers;
  for (const TruthStep& t : truth.steps) {
    Cover cover;
    for (size_t i = 0; i < plan.steps.size(); ++i) {
      if (!kind_and_text_match(t, plan.steps[i])) continue;
      if (auto filled = fill_slots(t, plan.steps[i].assignees)) {
        cover = {static_cast<int>(i), true, *filled};
        break;
      }
      if (cover.step < 0) cover.step = static_cast<int>(i);
    }
    if (cover.step >= 0 && !cover.full) {
      // Partial credit: slots keep a predicted assignee that may fill them.
      std::set<std::string> free(plan.steps[static_cast<size_t>(cover.step)].assignees.begin(),
                                 plan.steps[static_cast<size_t>(cover.step)].assignees.end());
      for (const auto& names : t.slots) {
        std::string robot = names.front();
        for (const std::string& name : names) {
          if (free.count(name) > 0) {
            robot = name;
            free.erase(name);
            break;
          }
        }
        cover.robots.push_back(robot);
      }
    }
    if (cover.step < 0 && !t.optional) out.notes.push_back("no step does '" + t.id + "'");
    if (cover.step >= 0 && !cover.full) {
      std::vector<std::string> wanted;
      for (const auto& names : t.slots) wanted.push_back(text::join(names, "|"));
      out.notes.push_back("'" + t.id + "' is done by " + text::join(plan.steps[static_cast<size_t>(cover.step)].assignees, "+") +
                          ", expected " + text::join(wanted, " + "));
    }
    if (cover.step >= 0) covers[t.id] = cover;
  }

  std::set<Pair> truth_pairs;
  for (const TruthStep& t : truth.steps) {
    auto cover = covers.find(t.id);
    if (cover == covers.end()) {
      if (t.optional) continue;
      for (const auto& names : t.slots) truth_pairs.insert({names.front(), t.id});
      continue;
    }
    for (const std::string& robot : cover->second.robots) truth_pairs.insert({robot, t.id});
  }
  std::set<Pair> predicted_pairs;
  std::set<std::string> working;  // robots doing some ground-truth step correctly
  for (const auto& [id, cover] : covers) {
    if (cover.full) working.insert(cover.robots.begin(), cover.robots.end());
  }
  bool extra_work = false;
  for (size_t i = 0; i < plan.steps.size(); ++i) {
    const PredictedStep& step = plan.steps[i];
    bool covered = false;
    for (const auto& [id, cover] : covers) {
      if (cover.step != static_cast<int>(i)) continue;
      covered = true;
      for (const std::string& robot : step.assignees) predicted_pairs.insert({robot, id});
    }
    if (covered) continue;
    for (const std::string& robot : step.assignees) predicted_pairs.insert({robot, "~" + step.id});
    const bool auxiliary = step.kind == "task" && !step.assignees.empty() &&
                           std::all_of(step.assignees.begin(), step.assignees.end(),
                                       [&](const std::string& r) { return working.count(r) > 0; });
    if (!auxiliary) {
      extra_work = true;
      out.notes.push_back("step " + describe(step) + " is not part of the expected plan");
    }
  }
  std::set<Pair> both;
  std::set_intersection(truth_pairs.begin(), truth_pairs.end(), predicted_pairs.begin(), predicted_pairs.end(),
                        std::inserter(both, both.begin()));
  std::set<Pair> any = truth_pairs;
  any.insert(predicted_pairs.begin(), predicted_pairs.end());
  out.iou = any.empty() ? 1.0 : static_cast<double>(both.size()) / static_cast<double>(any.size());

  bool all_covered = true;
  for (const TruthStep& t : truth.steps) {
    auto cover = covers.find(t.id);
    if (!t.optional && (cover == covers.end() || !cover->second.full)) all_covered = false;
  }
  out.ta = all_covered && !extra_work;
  out.order = true;
  for (const TruthStep& t : truth.steps) {
    auto later = covers.find(t.id);
    if (later == covers.end()) continue;
    for (const std::string& before : t.after) {
      auto earlier = covers.find(before);
      if (earlier == covers.end()) continue;
      const auto a = static_cast<size_t>(later->second.step);
      const auto b = static_cast<size_t>(earlier->second.step);
      if (a == b || depends(plan, a, b)) continue;
      out.order = false;
      out.notes.push_back("'" + t.id + "' (step " + plan.steps[a].id + ") must come after '" + before + "' (step " +
                          plan.steps[b].id + "), but does not depend on it");
    }
  }
  return out;
}

}  // namespace

json TaskScore::to_json() const {
  return {{"ta", ta}, {"tc", tc}, {"iou", iou}, {"exec", exec}, {"correct", correct}, {"checked", checked}, {"plan", plan}, {"notes", notes}};
}

TaskScore score_task(const TruthTask& truth, const PredictedPlan& plan) {
  TaskScore score;
  const std::set<std::string> accepted(truth.classification.begin(), truth.classification.end());
  bool classes_ok = !plan.classes.empty();
  for (const std::string& c : plan.classes) classes_ok = classes_ok && accepted.count(c) > 0;
  score.tc = classes_ok ? 1.0 : 0.0;
  if (!classes_ok) {
    score.notes.push_back("classification " + (plan.classes.empty() ? std::string("(none)") : text::join(plan.classes, ", ")) +
                          ", accepted: " + text::join(truth.classification, ", "));
  }
  size_t feasible = 0;
  size_t checked = 0;
  for (const PredictedStep& step : plan.steps) {
    feasible += step.infeasible ? 0 : 1;
    checked += step.checked ? 1 : 0;
    if (step.infeasible) score.notes.push_back("step " + describe(step) + " is infeasible (verifier)");
  }
  if (plan.steps.empty()) {
    score.exec = truth.infeasible() ? 1.0 : 0.0;
    score.checked = 1.0;
  } else {
    score.exec = static_cast<double>(feasible) / static_cast<double>(plan.steps.size());
    score.checked = static_cast<double>(checked) / static_cast<double>(plan.steps.size());
  }
  if (!plan.valid) {
    score.notes.push_back("the pipeline rejected the plan" + (plan.problems.empty() ? std::string() : ": " + plan.problems.front()));
  }

  if (truth.infeasible()) {
    const bool refused = plan.steps.empty() && classes_ok;
    score.ta = refused ? 1.0 : 0.0;
    score.iou = plan.steps.empty() ? 1.0 : 0.0;
    score.correct = plan.valid && refused ? 1.0 : 0.0;
    score.plan = "infeasible";
    if (!plan.steps.empty()) score.notes.push_back("the task is infeasible, but the plan has " + std::to_string(plan.steps.size()) + " steps");
    return score;
  }
  // Best alternative: correct structure first, then allocation, then overlap.
  std::tuple<bool, bool, double> best{false, false, -1.0};
  Evaluation chosen;
  for (const TruthPlan& alternative : truth.plans) {
    Evaluation e = evaluate(alternative, plan);
    std::tuple<bool, bool, double> key{e.ta && e.order, e.ta, e.iou};
    if (key > best) {
      best = key;
      chosen = e;
      score.plan = alternative.name;
    }
  }
  score.ta = chosen.ta ? 1.0 : 0.0;
  score.iou = chosen.iou;
  score.correct = plan.valid && classes_ok && chosen.ta && chosen.order && score.exec == 1.0 ? 1.0 : 0.0;
  score.notes.insert(score.notes.end(), chosen.notes.begin(), chosen.notes.end());
  return score;
}

}  // namespace comuros::evaluation
