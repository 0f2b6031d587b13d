#include "comuros/evaluation/runner.h"

#include <algorithm>
#include <atomic>
#include <set>
#include <thread>

#include "comuros/clock.h"
#include "comuros/evaluation/predicted_plan.h"
#include "comuros/task_manager/planning_session.h"

namespace comuros::evaluation {

using nlohmann::json;

namespace {

struct Job {
  const DatasetScenario* scenario = nullptr;
  const TruthTask* task = nullptr;
  int phrasing = 0;
  int repeat = 0;
};

json plan_json(const task_manager::SessionRound& round) {
  std::set<std::string> classes;
  for (const task_manager::ProposedGoal& g : round.round.plan.goals) classes.insert(g.classification);
  json steps = json::array();
  for (const task_manager::ProposedStep& s : round.round.plan.steps) {
    steps.push_back({{"id", s.id}, {"kind", to_string(s.kind)}, {"assignees", s.assignees},
                     {"task", s.kind == STEP_STOP ? std::string("STOP") : s.task}, {"depends_on", s.depends_on}});
  }
  json problems = round.round.problems;
  if (!round.round.failure.empty()) problems.push_back(round.round.failure);
  return {{"classification", classes}, {"steps", steps}, {"valid", round.round.valid()}, {"problems", problems},
          {"message", round.round.plan.message}};
}

TaskRun run_job(const Job& job, const RunOptions& options, const task_manager::Planner::Ask& ask) {
  TaskRun run;
  run.scenario = job.scenario->name;
  run.task = job.task->id;
  run.phrasing = job.phrasing;
  run.repeat = job.repeat;
  const auto started = std::chrono::steady_clock::now();
  const auto counting_ask = [&](const LlmRequest& request) -> Expected<LlmReply> {
    LlmRequest timed = request;
    timed.header().deadline_unix_s(wall_now_s() + static_cast<double>(options.timeout.count()));
    auto reply = ask(timed);
    if (reply) {  // called on this job's thread only
      run.prompt_tokens += reply->prompt_tokens();
      run.completion_tokens += reply->completion_tokens();
      run.cost_usd += reply->cost_usd();
    }
    return reply;
  };
  task_manager::PlanningSession session(job.scenario->scenario, options.brain, counting_ask);
  for (const std::string& command : job.task->setup) {
    if (!session.say(command)) {
      run.setup_ok = false;
      break;
    }
  }
  if (run.setup_ok) {
    if (!job.task->event.empty()) {
      session.event(job.task->event);
    } else {
      run.command = job.task->commands[static_cast<size_t>(job.phrasing)];
      session.say(run.command);
    }
    const task_manager::SessionRound& scored = session.rounds().back();
    run.attempts = scored.round.attempts;
    run.plan = plan_json(scored);
    run.score = score_task(*job.task, predicted_plan(scored));
  } else {
    const task_manager::SessionRound& failed = session.rounds().back();
    run.plan = plan_json(failed);
    run.score.notes.push_back("a setup command got no valid plan, so the event was not replanned (scored 0): " +
                              (failed.round.problems.empty() ? failed.round.failure : failed.round.problems.front()));
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return run;
}

}  // namespace

BenchResult run_benchmark(const Dataset& dataset, const RunOptions& options, const task_manager::Planner::Ask& ask,
                          const std::function<void(const TaskRun&, size_t, size_t)>& progress) {
  BenchResult result;
  result.set = dataset.set;
  result.repeats = options.repeats;
  result.profile = options.brain.profile == task_manager::Profile::kJson ? "json" : "comuros-text";
  std::vector<Job> jobs;
  for (const DatasetScenario& scenario : dataset.scenarios) {
    for (const TruthTask& task : scenario.tasks) {
      const size_t phrasings = task.event.empty() ? task.commands.size() : 1;
      for (size_t p = 0; p < phrasings; ++p) {
        for (int r = 0; r < options.repeats; ++r) jobs.push_back({&scenario, &task, static_cast<int>(p), r});
      }
    }
  }
  result.runs.resize(jobs.size());
  const auto started = std::chrono::steady_clock::now();
  std::atomic<size_t> next{0};
  std::atomic<size_t> done{0};
  const auto worker = [&] {
    for (size_t i = next++; i < jobs.size(); i = next++) {
      result.runs[i] = run_job(jobs[i], options, ask);
      const size_t finished = ++done;
      if (progress) progress(result.runs[i], finished, jobs.size());
    }
  };
  const size_t count = std::max<size_t>(1, std::min<size_t>(static_cast<size_t>(std::max(1, options.workers)), jobs.size()));
  std::vector<std::thread> threads;
  for (size_t i = 0; i < count; ++i) threads.emplace_back(worker);
  for (std::thread& thread : threads) thread.join();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace comuros::evaluation
