#include "process_incarnations.h"

#include <algorithm>

#include "comuros/bench/process_usage.h"

namespace comuros::cli {

void ProcessIncarnations::started(const std::string& name, pid_t pid, double t_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  int number = 0;
  for (const Incarnation& i : all_) {
    if (i.name == name) number = std::max(number, i.number + 1);
  }
  all_.push_back({name, number, pid, t_s, std::nullopt, {}});
}

void ProcessIncarnations::ended(const std::string& name, double t_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (Incarnation& i : all_) {
    if (i.name == name && !i.ended_s) i.ended_s = t_s;
  }
}

std::vector<std::pair<std::string, std::uint64_t>> ProcessIncarnations::sample(double t_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::pair<std::string, std::uint64_t>> read;
  for (Incarnation& i : all_) {
    if (i.ended_s) continue;
    if (const auto rss = bench::rss_kb(i.pid)) {
      i.samples.push_back({t_s, *rss});
      read.emplace_back(i.name, *rss);
    }
  }
  return read;
}

std::optional<pid_t> ProcessIncarnations::pid_of(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto i = all_.rbegin(); i != all_.rend(); ++i) {
    if (i->name == name && !i->ended_s) return i->pid;
  }
  return std::nullopt;
}

std::vector<std::string> ProcessIncarnations::names() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  for (const Incarnation& i : all_) {
    if (std::find(out.begin(), out.end(), i.name) == out.end()) out.push_back(i.name);
  }
  return out;
}

std::vector<Incarnation> ProcessIncarnations::all() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return all_;
}

std::vector<IncarnationSummary> ProcessIncarnations::summarize(double warmup_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<IncarnationSummary> out;
  for (const Incarnation& i : all_) {
    IncarnationSummary s;
    s.name = i.name;
    s.number = i.number;
    s.pid = i.pid;
    s.started_s = i.started_s;
    s.ended_s = i.ended_s;
    s.samples = i.samples.size();
    const auto warm = std::find_if(i.samples.begin(), i.samples.end(),
                                   [&](const RssSample& x) { return x.t_s >= i.started_s + warmup_s; });
    if (warm != i.samples.end()) {
      s.warmup_rss_kb = warm->rss_kb;
      s.end_rss_kb = i.samples.back().rss_kb;
      std::uint64_t max = 0;
      for (auto x = warm; x != i.samples.end(); ++x) max = std::max(max, x->rss_kb);
      s.max_rss_kb = max;
      s.window_s = i.samples.back().t_s - warm->t_s;
      if (warm->rss_kb > 0) {
        s.growth_pct = 100.0 * (static_cast<double>(*s.end_rss_kb) - static_cast<double>(warm->rss_kb)) /
                       static_cast<double>(warm->rss_kb);
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace comuros::cli
