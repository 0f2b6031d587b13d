// Summary statistics of a set of measurements (latencies, sizes): count,
// percentiles by nearest rank, mean and spread. One place for every benchmark.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace comuros::bench {

struct Summary {
  std::size_t n = 0;
  double min = 0, p50 = 0, p90 = 0, p99 = 0, max = 0, mean = 0;
  double stddev = 0;  // sample standard deviation (0 for n < 2)
  double iqr = 0;     // p75 - p25: the spread that ignores outliers
};

// Nearest-rank percentile of already sorted values, q in [0, 1]. 0 for none.
double percentile_sorted(const std::vector<double>& sorted, double q);
Summary summarize(std::vector<double> values);

// {"n", "min", "p50", "p90", "p99", "max", "mean", "stddev", "iqr"}
nlohmann::json to_json(const Summary& summary);
// "p50 1.230 p99 4.560 (n 200, iqr 0.100)" with `decimals` digits after the point.
std::string brief(const Summary& summary, int decimals = 3);

}  // namespace comuros::bench
