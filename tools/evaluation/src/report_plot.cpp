// The correctness chart: one group of bars per scenario, one bar per model,
// drawn with OpenCV so the benchmark needs no plotting tool.
#include <algorithm>
#include <cstdio>
#include <map>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "comuros/evaluation/report.h"

namespace comuros::evaluation {

namespace {

const std::vector<cv::Scalar>& palette() {  // BGR
  static const std::vector<cv::Scalar> colors{{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214},
                                              {189, 103, 148}, {75, 86, 140}, {194, 119, 227}, {127, 127, 127}};
  return colors;
}

}  // namespace

Status write_correctness_plot(const std::vector<BenchResult>& results, const std::filesystem::path& png) {
  if (results.empty()) return make_error(ErrorCode::kInvalidArgument, "nothing to plot");
  std::vector<std::string> scenarios;
  std::vector<std::map<std::string, double>> correct(results.size());
  for (size_t m = 0; m < results.size(); ++m) {
    std::map<std::string, std::vector<const TaskRun*>> by;
    for (const TaskRun& run : results[m].runs) {
      if (m == 0 && by[run.scenario].empty() && std::find(scenarios.begin(), scenarios.end(), run.scenario) == scenarios.end()) {
        scenarios.push_back(run.scenario);
      }
      by[run.scenario].push_back(&run);
    }
    for (const auto& [name, runs] : by) correct[m][name] = summarize(runs).correct;
  }
  const int groups = static_cast<int>(scenarios.size());
  const int models = static_cast<int>(results.size());
  const int bar = std::max(6, 48 / models);
  const int group_width = bar * models + 14;
  const int left = 70, top = 60, plot_h = 360, bottom = 190;
  const int width = std::max(640, left + groups * group_width + 30 + 260);
  const int height = top + plot_h + bottom;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  cv::putText(image, "Correctness per scenario (" + results.front().set + " set)", {left, 32}, font, 0.7, {0, 0, 0}, 2, cv::LINE_AA);
  for (int tick = 0; tick <= 10; tick += 2) {  // y axis: 0 .. 1
    const int y = top + plot_h - plot_h * tick / 10;
    cv::line(image, {left, y}, {left + groups * group_width, y}, {225, 225, 225}, 1);
    char label[8];
    std::snprintf(label, sizeof label, "%.1f", tick / 10.0);
    cv::putText(image, label, {left - 40, y + 5}, font, 0.45, {60, 60, 60}, 1, cv::LINE_AA);
  }
  cv::line(image, {left, top}, {left, top + plot_h}, {0, 0, 0}, 1);
  cv::line(image, {left, top + plot_h}, {left + groups * group_width, top + plot_h}, {0, 0, 0}, 1);
  for (int g = 0; g < groups; ++g) {
    const int x0 = left + g * group_width + 7;
    for (int m = 0; m < models; ++m) {
      const auto found = correct[static_cast<size_t>(m)].find(scenarios[static_cast<size_t>(g)]);
      const double value = found == correct[static_cast<size_t>(m)].end() ? 0.0 : found->second;
      const int h = static_cast<int>(value * plot_h + 0.5);
      const cv::Scalar color = palette()[static_cast<size_t>(m) % palette().size()];
      cv::rectangle(image, cv::Point(x0 + m * bar, top + plot_h - std::max(h, 1)), cv::Point(x0 + (m + 1) * bar - 2, top + plot_h),
                    color, cv::FILLED);
    }
    // Scenario names, rotated: drawn on a one-line strip, rotated, copied below the axis.
    const std::string name = scenarios[static_cast<size_t>(g)].substr(0, 26);
    cv::Mat line(18, bottom - 10, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(line, name, {2, 13}, font, 0.42, {0, 0, 0}, 1, cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(line, rotated, cv::ROTATE_90_CLOCKWISE);  // reads top to bottom
    const int x = x0 + (group_width - 14) / 2 - rotated.cols / 2;
    if (x >= 0 && x + rotated.cols <= width) rotated.copyTo(image(cv::Rect(x, top + plot_h + 6, rotated.cols, rotated.rows)));
  }
  const int legend_x = left + groups * group_width + 30;
  for (int m = 0; m < models; ++m) {
    const int y = top + 10 + m * 26;
    cv::rectangle(image, cv::Point(legend_x, y), cv::Point(legend_x + 16, y + 16), palette()[static_cast<size_t>(m) % palette().size()], cv::FILLED);
    std::vector<const TaskRun*> all;
    for (const TaskRun& run : results[static_cast<size_t>(m)].runs) all.push_back(&run);
    char mean[16];
    std::snprintf(mean, sizeof mean, " (%.2f)", summarize(all).correct);
    std::string label = results[static_cast<size_t>(m)].llm;
    if (label.size() > 26) label = label.substr(0, 26) + "..";
    cv::putText(image, label + mean, {legend_x + 22, y + 13}, font, 0.42, {0, 0, 0}, 1, cv::LINE_AA);
  }
  try {
    if (!cv::imwrite(png.string(), image)) return make_error(ErrorCode::kFailed, png.string() + ": could not write the PNG");
  } catch (const cv::Exception& error) {
    return make_error(ErrorCode::kFailed, png.string() + ": " + error.what());
  }
  return {};
}

}  // namespace comuros::evaluation
