// `comuros bench planning`: the paper's planning benchmark (section IV) over
// a dataset (scenarios/benchmark), one or more models, printed as a table and
// written as JSON and a PNG chart of per-scenario correctness per model.
#include "bench_registry.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <spdlog/spdlog.h>

#include "comuros/evaluation/dataset.h"
#include "comuros/evaluation/model_ask.h"
#include "comuros/evaluation/report.h"
#include "comuros/evaluation/runner.h"
#include "comuros/service/args.h"

namespace comuros::cli {
namespace {

using nlohmann::json;

constexpr const char* kUsage =
    "--dataset DIR [--set main|replanning|phrasing] --llm SPEC [--llm SPEC]... [--repeats N] "
    "[--workers N] [--profile json|comuros-text] [--temperature T] [--config FILE] [--audit FILE|-] "
    "[--json OUT] [--plot PNG] [--quiet]";

int usage_error(const std::string& message) { return bench_usage_error("planning", kUsage, message); }

int bench_planning(int argc, char** argv) {
  auto args = service::Args::parse(argc, argv,
                                   {"dataset", "set", "llm", "repeats", "workers", "profile", "temperature", "config",
                                    "audit", "json", "plot", "quiet!"},
                                   3);
  if (!args) return usage_error(args.error().message);
  if (!args->has("dataset")) return usage_error("--dataset DIR is required (e.g. scenarios/benchmark)");
  if (!args->has("llm")) return usage_error("--llm SPEC is required (builtin, openai:MODEL@URL, ollama:MODEL@URL)");
  auto repeats = integer_option(*args, "repeats", 1, 1, 1000);
  if (!repeats) return usage_error(repeats.error().message);
  auto workers = integer_option(*args, "workers", 4, 1, 256);
  if (!workers) return usage_error(workers.error().message);
  auto profile = task_manager::parse_profile(args->get("profile", "json"));
  if (!profile) return usage_error("--profile: " + profile.error().message);
  evaluation::RunOptions options;
  options.repeats = *repeats;
  options.workers = *workers;
  options.brain.profile = *profile;
  if (args->has("temperature")) {
    try {
      options.brain.temperature = std::stod(args->get("temperature"));
    } catch (const std::exception&) {
      return usage_error("--temperature '" + args->get("temperature") + "' is not a number (example: 0.5)");
    }
  }
  // Quiet by default: rejected plans are part of what is measured, not news.
  if (std::getenv("COMUROS_LOG_LEVEL") == nullptr) spdlog::set_level(spdlog::level::err);

  auto dataset = evaluation::load_dataset(args->get("dataset"), args->get("set", "main"));
  if (!dataset) {
    std::fprintf(stderr, "comuros bench planning: %s\n", dataset.error().message.c_str());
    return 2;
  }
  std::vector<evaluation::BenchResult> results;
  for (const std::string& llm : args->values("llm")) {
    auto ask = evaluation::model_ask({llm, args->get("config"), args->get("audit")});
    if (!ask) {
      std::fprintf(stderr, "comuros bench planning: %s\n", ask.error().message.c_str());
      return 2;
    }
    const bool quiet = args->has("quiet");
    evaluation::BenchResult result = evaluation::run_benchmark(
        *dataset, options, *ask, [&](const evaluation::TaskRun& run, size_t done, size_t total) {
          if (!quiet) std::fprintf(stderr, "\r%s: %zu/%zu %-40.40s", llm.c_str(), done, total, (run.scenario + "/" + run.task).c_str());
        });
    if (!quiet) std::fprintf(stderr, "\n");
    result.llm = llm;
    results.push_back(std::move(result));
  }
  std::printf("%s", evaluation::report_table(results).c_str());
  if (args->has("json")) {
    json out = {{"dataset", args->get("dataset")}, {"set", dataset->set}, {"models", json::array()}};
    for (const evaluation::BenchResult& result : results) out["models"].push_back(evaluation::report_json(result));
    std::ofstream file(args->get("json"));
    file << out.dump(1) << "\n";
    if (!file) {
      std::fprintf(stderr, "comuros bench planning: --json %s: could not write the file\n", args->get("json").c_str());
      return 1;
    }
  }
  std::string plot = args->get("plot");
  if (plot.empty() && args->has("json")) {
    plot = args->get("json");
    const size_t dot = plot.rfind(".json");
    plot = (dot != std::string::npos && dot + 5 == plot.size() ? plot.substr(0, dot) : plot) + ".png";
  }
  if (!plot.empty()) {
    if (Status written = evaluation::write_correctness_plot(results, plot); !written) {
      std::fprintf(stderr, "comuros bench planning: --plot: %s\n", written.error().message.c_str());
      return 1;
    }
    std::printf("wrote %s%s%s\n", args->has("json") ? args->get("json").c_str() : "", args->has("json") ? " and " : "", plot.c_str());
  }
  return 0;
}

const bool registered = register_benchmark(
    "planning", {kUsage, "score the planning pipeline on a benchmark dataset (TA, TC, IoU, Exec, correctness)", bench_planning});

}  // namespace
}  // namespace comuros::cli
