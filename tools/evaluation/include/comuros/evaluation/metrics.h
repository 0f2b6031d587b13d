// The paper's planning metrics (section III.D), computed without a human in
// the loop from a task's ground truth and the plan the pipeline produced:
//   TA    1 when every required ground-truth step is done by the right
//         robots (interchangeable robots allowed) and nobody does unrelated
//         work (extra steps only by robots already doing their own part,
//         e.g. "go to the bottle" before "pick the bottle");
//   TC    1 when every goal's classification is one the task accepts;
//   IoU   |P ∩ G| / |P ∪ G| over (robot, task) pairs: a predicted step that
//         covers ground-truth step g gives (robot, g) per assignee, one that
//         covers nothing gives (robot, its own id);
//   Exec  share of predicted steps the verifier's simulation does not find
//         infeasible (no steps: 1 for an infeasible task, else 0);
//   Correctness 1 when the plan passed the pipeline's checks (reader and
//         verifier), TC = 1, and it matches an accepted plan: TA holds and
//         every ground-truth ordering ("after") is kept by the dependencies.
// The best accepted alternative is the one that is correct, else has TA,
// else the highest IoU.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "comuros/evaluation/ground_truth.h"

namespace comuros::evaluation {

struct PredictedStep {
  std::string id;
  std::string kind = "task";  // task | stop | human
  std::vector<std::string> assignees;
  std::string task;
  std::vector<std::string> depends_on;
  bool infeasible = false;    // the verifier's simulation failed it
  bool checked = false;       // the verifier could turn it into primitive calls
};

struct PredictedPlan {
  bool valid = false;                  // passed plan reader and verifier
  std::vector<std::string> classes;    // each goal's classification
  std::vector<PredictedStep> steps;
  std::vector<std::string> problems;   // why it is not valid
};

struct TaskScore {
  double ta = 0.0;
  double tc = 0.0;
  double iou = 0.0;
  double exec = 0.0;
  double correct = 0.0;
  double checked = 0.0;            // share of steps the verifier could check
  std::string plan;                // the accepted alternative it was scored against
  std::vector<std::string> notes;  // why a metric is not 1
  nlohmann::json to_json() const;
};

// Does `text` contain every word group of `match` (any alternative of each)?
bool text_matches(const std::vector<std::vector<std::string>>& match, const std::string& text);

TaskScore score_task(const TruthTask& truth, const PredictedPlan& plan);

}  // namespace comuros::evaluation
