#include <map>

#include "comuros/evaluation/report.h"

namespace comuros::evaluation {

using nlohmann::json;

json report_json(const BenchResult& result) {
  std::vector<std::string> scenario_order;
  std::map<std::string, std::vector<std::string>> task_order;
  std::map<std::string, std::vector<const TaskRun*>> by_scenario;
  std::map<std::pair<std::string, std::string>, std::vector<const TaskRun*>> by_task;
  std::vector<const TaskRun*> all;
  for (const TaskRun& run : result.runs) {
    if (by_scenario[run.scenario].empty()) scenario_order.push_back(run.scenario);
    auto& task_runs = by_task[{run.scenario, run.task}];
    if (task_runs.empty()) task_order[run.scenario].push_back(run.task);
    by_scenario[run.scenario].push_back(&run);
    task_runs.push_back(&run);
    all.push_back(&run);
  }
  json scenarios = json::array();
  for (const std::string& name : scenario_order) {
    json tasks = json::array();
    for (const std::string& id : task_order[name]) {
      json runs = json::array();
      for (const TaskRun* run : by_task[{name, id}]) {
        runs.push_back({{"command", run->command}, {"phrasing", run->phrasing}, {"repeat", run->repeat},
                        {"setup_ok", run->setup_ok}, {"attempts", run->attempts}, {"plan", run->plan},
                        {"score", run->score.to_json()}, {"prompt_tokens", run->prompt_tokens},
                        {"completion_tokens", run->completion_tokens}, {"cost_usd", run->cost_usd}, {"seconds", run->seconds}});
      }
      tasks.push_back({{"id", id}, {"summary", summarize(by_task[{name, id}]).to_json()}, {"runs", runs}});
    }
    scenarios.push_back({{"name", name}, {"summary", summarize(by_scenario[name]).to_json()}, {"tasks", tasks}});
  }
  return {{"set", result.set}, {"llm", result.llm}, {"profile", result.profile}, {"repeats", result.repeats},
          {"seconds", result.seconds}, {"aggregate", summarize(all).to_json()}, {"scenarios", scenarios}};
}

}  // namespace comuros::evaluation
