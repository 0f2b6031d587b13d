// The ground truth of one benchmark task, as written in a scenario's
// tasks.json (format in docs/benchmark.md):
//   {"id", "command" | "phrasings": [...], "setup": [...], "event",
//    "classification": ["sequential", "independent"],   accepted classes
//    "plans": [{"name", "steps": [{"id", "kind", "assignees", "match",
//                                   "after", "optional"}]}],  accepted plans
//    "why": "how the ground truth was decided"}
// A step's `assignees` are slots: a robot name, or a list of interchangeable
// robots any one of which may fill the slot; a team step has several slots.
// `match` are word groups a step text must contain ("pick|grab|grasp", each
// alternative a word prefix with an inflection, or several words in a row).
// An infeasible task has classification ["infeasible"] and no plans.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "comuros/expected.h"

namespace comuros::evaluation {

struct TruthStep {
  std::string id;
  std::string kind = "task";                        // task | stop | human
  std::vector<std::vector<std::string>> slots;      // each: interchangeable robots (one fills it)
  std::vector<std::vector<std::string>> match;      // word groups; each group: alternatives
  std::vector<std::string> after;                   // truth step ids that must come first
  bool optional = false;                            // acceptable, not required (e.g. "go to X" before "pick X")
};

struct TruthPlan {
  std::string name;
  std::vector<TruthStep> steps;
};

struct TruthTask {
  std::string id;
  std::vector<std::string> commands;        // "command", or the phrasing set's "phrasings"
  std::vector<std::string> setup;           // commands planned (and started) before the scored round
  std::string event;                        // replanning: the scored round is this event
  std::vector<std::string> classification;  // accepted
  std::vector<TruthPlan> plans;             // accepted alternatives; empty when infeasible
  std::string why;
  bool infeasible() const;
};

// `where` names the file for errors ("scenarios/benchmark/main/home/tasks.json: tasks[1].plans[0].steps[2].after: ...").
// `robots`: the scenario's robot names (every slot must name one, or "human").
Expected<TruthTask> read_truth_task(const nlohmann::json& node, const std::string& where, const std::vector<std::string>& robots);

}  // namespace comuros::evaluation
