// Runs every task of a dataset through the real planning pipeline (prompt,
// model through the gateway's Router, plan reader, verifier: the code path of
// `comuros plan`, task_manager::PlanningSession) on a pool of workers, and
// scores each run against the ground truth.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "comuros/evaluation/dataset.h"
#include "comuros/evaluation/metrics.h"
#include "comuros/expected.h"
#include "comuros/task_manager/brain.h"

namespace comuros::evaluation {

struct RunOptions {
  int repeats = 1;
  int workers = 4;
  task_manager::BrainOptions brain;  // profile, temperature
  std::chrono::seconds timeout{180};  // per model request
};

struct TaskRun {
  std::string scenario;
  std::string task;
  int phrasing = 0;          // index into the task's commands
  int repeat = 0;
  std::string command;       // what the user said in the scored round ("" for an event)
  bool setup_ok = true;      // replanning: the setup commands got valid plans
  int attempts = 0;          // model requests of the scored round
  nlohmann::json plan;       // the scored round's plan: classification, steps
  TaskScore score;
  uint64_t prompt_tokens = 0;  // all rounds of the run, setup included
  uint64_t completion_tokens = 0;
  double cost_usd = 0.0;
  double seconds = 0.0;
};

struct BenchResult {
  std::string set;
  std::string llm;
  std::string profile;
  int repeats = 1;
  double seconds = 0.0;
  std::vector<TaskRun> runs;  // in dataset order (scenario, task, phrasing, repeat)
};

// `ask` is shared by all workers and must be thread-safe (gateway::Router is).
// `progress` (optional) is called after each run, from a worker thread.
BenchResult run_benchmark(const Dataset& dataset, const RunOptions& options, const task_manager::Planner::Ask& ask,
                          const std::function<void(const TaskRun&, size_t done, size_t total)>& progress = {});

}  // namespace comuros::evaluation
