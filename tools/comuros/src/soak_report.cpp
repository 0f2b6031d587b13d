#include "soak_report.h"

#include <algorithm>

namespace comuros::cli {

using nlohmann::json;

std::string process_label(const std::string& name) {
  if (name == "world-sim") return "world";
  if (name == "llm-gateway") return "gateway";
  if (name == "event-classifier") return "classifier";
  if (name == "task-manager") return "task-mgr";
  if (name.rfind("driver-sim/", 0) == 0) return "d/" + name.substr(11);
  if (name.rfind("robot-agent/", 0) == 0) return "a/" + name.substr(12);
  return name;
}

namespace {

int column_width(const std::string& name) { return std::max<int>(9, static_cast<int>(process_label(name).size()) + 1); }

std::string mb(std::uint64_t kb) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", static_cast<double>(kb) / 1024.0);
  return text;
}

json optional_number(const std::optional<std::uint64_t>& v) { return v ? json(*v) : json(nullptr); }
json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

}  // namespace

void print_rss_header(std::FILE* out, const std::vector<std::string>& names) {
  std::fprintf(out, "RSS (MB) per process over time (d/ = driver-sim, a/ = robot-agent):\n%8s %6s", "t (s)", "rounds");
  for (const std::string& name : names) std::fprintf(out, " %*s", column_width(name), process_label(name).c_str());
  std::fprintf(out, "\n");
  std::fflush(out);
}

void print_rss_row(std::FILE* out, double t_s, int rounds_done, const std::vector<std::string>& names,
                   const std::vector<std::pair<std::string, std::uint64_t>>& sample) {
  std::fprintf(out, "%8.0f %6d", t_s, rounds_done);
  for (const std::string& name : names) {
    std::string cell = "-";
    for (const auto& [sampled, kb] : sample) {
      if (sampled == name) cell = mb(kb);
    }
    std::fprintf(out, " %*s", column_width(name), cell.c_str());
  }
  std::fprintf(out, "\n");
  std::fflush(out);
}

void print_summary(std::FILE* out, const SoakConfig& config, const SoakResult& result) {
  size_t completed = 0, timed_out = 0, cut_off = 0;
  for (const RoundRecord& r : result.rounds) {
    if (r.outcome == "completed") ++completed;
    else if (r.outcome == "timed-out") ++timed_out;
    else ++cut_off;
  }
  std::fprintf(out, "\nSoak of %s: %.0f s, seed %llu (--seed %llu replays the faults' choice and moments)\n",
               result.scenario.c_str(), result.duration_s, result.seed, result.seed);
  std::fprintf(out, "Rounds: %zu completed, %zu timed out (> %.0f s), %zu cut off by the end of the run\n", completed,
               timed_out, config.round_timeout_s, cut_off);
  std::fprintf(out, "Faults: %zu\n", result.disruptions.size());
  for (const DisruptionRecord& d : result.disruptions) {
    std::fprintf(out, "  %7.1f s  round %-3d %-7s %-24s %s%s\n", d.t_s, d.round, d.kind.c_str(), d.process.c_str(),
                 d.detail.c_str(),
                 d.recovered || d.kind == "freeze" ? "" : d.cut_off ? " (cut off by the end of the run)" : " (NOT recovered)");
  }
  std::fprintf(out, "RSS after a warm-up of %.0f s per incarnation (#0 = started with the system, #N = N-th restart):\n",
               config.warmup_s);
  std::fprintf(out, "  %-24s %3s %9s %9s %9s %9s %8s %8s\n", "process", "#", "from (s)", "warm (MB)", "end (MB)",
               "max (MB)", "growth", "over (s)");
  for (const IncarnationSummary& p : result.processes) {
    if (!p.warmup_rss_kb) {
      std::fprintf(out, "  %-24s %3d %9.0f %9s %9s %9s %8s %8s  (no sample after its warm-up)\n", p.name.c_str(),
                   p.number, p.started_s, "-", "-", "-", "-", "-");
      continue;
    }
    std::fprintf(out, "  %-24s %3d %9.0f %9s %9s %9s %7.1f%% %8.0f\n", p.name.c_str(), p.number, p.started_s,
                 mb(*p.warmup_rss_kb).c_str(), mb(*p.end_rss_kb).c_str(), mb(*p.max_rss_kb).c_str(),
                 p.growth_pct.value_or(0.0), p.window_s);
  }
  std::fprintf(out, "Stuck tasks: %zu\n", result.stuck.size());
  for (const StuckTask& s : result.stuck) {
    std::fprintf(out, "  round %d  %s  step %s  robots %s  '%s'  %.0f s without progress from %.0f s%s\n", s.round,
                 s.source.c_str(), s.step.empty() ? "-" : s.step.c_str(), s.robots.empty() ? "-" : s.robots.c_str(),
                 s.task.c_str(), s.stuck_s, s.since_s, s.cleared ? " (flag cleared later: the step moved or ended)" : "");
  }
  if (result.failures.empty()) {
    std::fprintf(out, "Result: PASS (no stuck task, every round finished%s)\n",
                 result.fail_on_growth ? ", RSS growth within the target" : "");
  } else {
    std::fprintf(out, "Result: FAIL\n");
    for (const std::string& f : result.failures) std::fprintf(out, "  - %s\n", f.c_str());
  }
  std::fflush(out);
}

void judge(const SoakConfig& config, SoakResult& result) {
  for (const StuckTask& s : result.stuck) {
    result.failures.push_back(s.source == "watchdog"
                                  ? "round " + std::to_string(s.round) + ": step " + s.step + " (" + s.robots +
                                        ") stalled (watchdog)"
                                  : "round " + std::to_string(s.round) + " did not finish within its timeout: " + s.task);
  }
  for (const DisruptionRecord& d : result.disruptions) {
    // A fault the run's end cut short proves nothing either way.
    if (!d.recovered && !d.cut_off && (d.kind == "kill" || d.kind == "exited")) {
      result.failures.push_back(d.process + " was not ready again after its restart: " + d.detail);
    }
    if (d.kind == "exited") result.failures.push_back(d.process + " exited on its own: " + d.detail);
  }
  if (result.fail_on_growth) {
    for (const IncarnationSummary& p : result.processes) {
      if (p.growth_pct && p.window_s >= config.growth_min_window_s && *p.growth_pct > config.growth_target_pct) {
        char text[200];
        std::snprintf(text, sizeof text, "%s #%d grew %.1f%% over %.0f s after warm-up (target %.1f%%)", p.name.c_str(),
                      p.number, *p.growth_pct, p.window_s, config.growth_target_pct);
        result.failures.push_back(text);
      }
    }
  }
}

json to_json(const SoakConfig& config, const SoakResult& result, const ProcessIncarnations& incarnations) {
  json out;
  out["scenario"] = result.scenario;
  out["config"] = config.file.string();
  out["seed"] = result.seed;
  out["duration_s"] = result.duration_s;
  out["warmup_s"] = config.warmup_s;
  out["sample_every_s"] = config.sample_every_s;
  out["watchdog_s"] = config.watchdog_s;
  out["round_timeout_s"] = config.round_timeout_s;
  size_t completed = 0, timed_out = 0;
  out["rounds"] = json::array();
  for (const RoundRecord& r : result.rounds) {
    completed += r.outcome == "completed" ? 1 : 0;
    timed_out += r.outcome == "timed-out" ? 1 : 0;
    out["rounds"].push_back({{"number", r.number}, {"commands", r.commands}, {"started_s", r.started_s},
                             {"ended_s", r.ended_s}, {"outcome", r.outcome}, {"detail", r.detail},
                             {"resends", r.resends}});
  }
  out["rounds_completed"] = completed;
  out["rounds_timed_out"] = timed_out;
  out["disruptions"] = json::array();
  for (const DisruptionRecord& d : result.disruptions) {
    out["disruptions"].push_back({{"t_s", d.t_s}, {"round", d.round}, {"kind", d.kind}, {"process", d.process},
                                  {"pid", d.pid}, {"new_pid", d.new_pid}, {"restart_after_s", d.restart_after_s},
                                  {"recovered", d.recovered}, {"cut_off", d.cut_off}, {"ready_after_s", d.ready_after_s},
                                  {"detail", d.detail}});
  }
  // Per incarnation the figures and the whole curve ([t_s, kB] pairs).
  out["processes"] = json::array();
  for (const IncarnationSummary& p : result.processes) {
    out["processes"].push_back({{"name", p.name}, {"incarnation", p.number}, {"pid", p.pid}, {"started_s", p.started_s},
                                {"ended_s", p.ended_s ? json(*p.ended_s) : json(nullptr)}, {"samples", p.samples},
                                {"warmup_rss_kb", optional_number(p.warmup_rss_kb)},
                                {"end_rss_kb", optional_number(p.end_rss_kb)},
                                {"max_rss_kb", optional_number(p.max_rss_kb)},
                                {"growth_pct", optional_number(p.growth_pct)}, {"window_s", p.window_s}});
  }
  for (const Incarnation& i : incarnations.all()) {
    json curve = json::array();
    for (const RssSample& x : i.samples) curve.push_back({x.t_s, x.rss_kb});
    for (json& p : out["processes"]) {
      if (p["name"] == i.name && p["incarnation"] == i.number) p["rss_kb"] = curve;
    }
  }
  out["stuck"] = json::array();
  for (const StuckTask& s : result.stuck) {
    out["stuck"].push_back({{"source", s.source}, {"round", s.round}, {"step", s.step}, {"robots", s.robots},
                            {"task", s.task}, {"since_s", s.since_s}, {"stuck_s", s.stuck_s}, {"cleared", s.cleared}});
  }
  out["fail_on_growth"] = result.fail_on_growth;
  out["failures"] = result.failures;
  out["passed"] = result.failures.empty();
  return out;
}

}  // namespace comuros::cli
