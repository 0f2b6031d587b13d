#include "comuros/bench/stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace comuros::bench {

double percentile_sorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const double rank = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size()));
  const std::size_t index = rank < 1.0 ? 0 : static_cast<std::size_t>(rank) - 1;
  return sorted[std::min(index, sorted.size() - 1)];
}

Summary summarize(std::vector<double> values) {
  Summary out;
  out.n = values.size();
  if (values.empty()) return out;
  std::sort(values.begin(), values.end());
  out.min = values.front();
  out.max = values.back();
  out.p50 = percentile_sorted(values, 0.50);
  out.p90 = percentile_sorted(values, 0.90);
  out.p99 = percentile_sorted(values, 0.99);
  out.iqr = percentile_sorted(values, 0.75) - percentile_sorted(values, 0.25);
  out.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  if (values.size() > 1) {
    double squares = 0.0;
    for (const double value : values) squares += (value - out.mean) * (value - out.mean);
    out.stddev = std::sqrt(squares / static_cast<double>(values.size() - 1));
  }
  return out;
}

nlohmann::json to_json(const Summary& summary) {
  return {{"n", summary.n},       {"min", summary.min},   {"p50", summary.p50},
          {"p90", summary.p90},   {"p99", summary.p99},   {"max", summary.max},
          {"mean", summary.mean}, {"stddev", summary.stddev}, {"iqr", summary.iqr}};
}

std::string brief(const Summary& summary, int decimals) {
  auto number = [decimals](double value) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
    return std::string(buffer);
  };
  return "p50 " + number(summary.p50) + " p99 " + number(summary.p99) + " (n " + std::to_string(summary.n) + ", iqr " +
         number(summary.iqr) + ")";
}

}  // namespace comuros::bench
