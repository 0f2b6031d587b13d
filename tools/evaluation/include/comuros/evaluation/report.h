// Reports of benchmark results: metric means per task, per scenario and
// overall (with token and cost totals), as JSON, as a terminal table, and as
// a PNG bar chart of per-scenario correctness per model (the paper's Fig. 6).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "comuros/evaluation/runner.h"
#include "comuros/expected.h"

namespace comuros::evaluation {

struct Summary {
  size_t runs = 0;
  double ta = 0.0, tc = 0.0, iou = 0.0, exec = 0.0, correct = 0.0, checked = 0.0;  // means
  uint64_t prompt_tokens = 0, completion_tokens = 0;
  double cost_usd = 0.0;
  nlohmann::json to_json() const;
};

Summary summarize(const std::vector<const TaskRun*>& runs);

// {set, llm, profile, repeats, seconds, aggregate, scenarios: [{name, summary,
//  tasks: [{id, summary, runs: [{command, phrasing, repeat, plan, score, ...}]}]}]}
nlohmann::json report_json(const BenchResult& result);

// One row per scenario, then the aggregate; several results side by side (one per model).
std::string report_table(const std::vector<BenchResult>& results);

// Grouped bars: one group per scenario, one bar per model (correctness 0-1).
Status write_correctness_plot(const std::vector<BenchResult>& results, const std::filesystem::path& png);

}  // namespace comuros::evaluation
