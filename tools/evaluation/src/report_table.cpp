#include <cstdio>
#include <map>

#include "comuros/evaluation/report.h"

namespace comuros::evaluation {

namespace {

std::string row(const std::string& label, const Summary& s) {
  char line[160];
  std::snprintf(line, sizeof line, "%-28.28s %5.2f %5.2f %5.2f %5.2f %5.2f %zu\n", label.c_str(), s.ta, s.tc, s.iou, s.exec,
                s.correct, s.runs);
  return line;
}

}  // namespace

std::string report_table(const std::vector<BenchResult>& results) {
  std::string out;
  for (const BenchResult& result : results) {
    out += "model " + result.llm + " (" + result.profile + "), set " + result.set + ", repeats " + std::to_string(result.repeats) + "\n";
    out += "scenario                        TA    TC   IoU  Exec  Corr runs\n";
    std::vector<std::string> order;
    std::map<std::string, std::vector<const TaskRun*>> by_scenario;
    std::vector<const TaskRun*> all;
    for (const TaskRun& run : result.runs) {
      if (by_scenario[run.scenario].empty()) order.push_back(run.scenario);
      by_scenario[run.scenario].push_back(&run);
      all.push_back(&run);
    }
    for (const std::string& name : order) out += row(name, summarize(by_scenario[name]));
    const Summary total = summarize(all);
    out += row("ALL", total);
    char totals[160];
    std::snprintf(totals, sizeof totals, "tokens %llu prompt + %llu completion, cost $%.4f, %.1f s, verifier could check %.0f%% of steps\n\n",
                  static_cast<unsigned long long>(total.prompt_tokens), static_cast<unsigned long long>(total.completion_tokens),
                  total.cost_usd, result.seconds, total.checked * 100.0);
    out += totals;
  }
  return out;
}

}  // namespace comuros::evaluation
