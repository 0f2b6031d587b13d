#include "comuros/evaluation/report.h"

namespace comuros::evaluation {

using nlohmann::json;

json Summary::to_json() const {
  return {{"runs", runs}, {"ta", ta}, {"tc", tc}, {"iou", iou}, {"exec", exec}, {"correctness", correct},
          {"checked", checked}, {"prompt_tokens", prompt_tokens}, {"completion_tokens", completion_tokens}, {"cost_usd", cost_usd}};
}

Summary summarize(const std::vector<const TaskRun*>& runs) {
  Summary s;
  for (const TaskRun* run : runs) {
    ++s.runs;
    s.ta += run->score.ta;
    s.tc += run->score.tc;
    s.iou += run->score.iou;
    s.exec += run->score.exec;
    s.correct += run->score.correct;
    s.checked += run->score.checked;
    s.prompt_tokens += run->prompt_tokens;
    s.completion_tokens += run->completion_tokens;
    s.cost_usd += run->cost_usd;
  }
  if (s.runs > 0) {
    const auto n = static_cast<double>(s.runs);
    s.ta /= n;
    s.tc /= n;
    s.iou /= n;
    s.exec /= n;
    s.correct /= n;
    s.checked /= n;
  }
  return s;
}

}  // namespace comuros::evaluation
