// comuros record FILE (--topics a,b | --all) [--duration S]: record DDS topics
// of the running system (COMUROS_DOMAIN/COMUROS_PARTITION) to a file for
// `comuros play`, debugging and regression tests.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <thread>

#include "command.h"
#include "comuros/dds/participant.h"
#include "comuros/record/recorder.h"
#include "comuros/service/args.h"
#include "comuros/text.h"
#include "live_system.h"

namespace comuros::cli {

namespace {

constexpr const char* kUsage = "usage: comuros record FILE (--topics TOPIC,... | --all) [--duration S]";

std::atomic<bool> stop{false};
void on_signal(int) { stop = true; }

int record_command(int argc, char** argv) {
  auto args = service::Args::parse(argc, argv, {"topics", "all!", "duration"}, 2);
  if (!args || args->positional().size() != 1) {
    std::fprintf(stderr, "comuros record: %s\n%s\n", args ? "give exactly one output FILE" : args.error().message.c_str(), kUsage);
    return 2;
  }
  if (args->has("all") == args->has("topics")) {
    std::fprintf(stderr, "comuros record: give either --topics TOPIC,... or --all\n%s\n", kUsage);
    return 2;
  }
  std::vector<std::string> names;
  for (const std::string& list : args->values("topics")) {
    for (const std::string& name : text::split(list, ',')) {
      if (!text::trim(name).empty()) names.push_back(text::trim(name));
    }
  }
  auto topics = record::select_topics(names, args->has("all"));
  if (!topics) {
    std::fprintf(stderr, "comuros record: --topics: %s\n", topics.error().message.c_str());
    return 2;
  }
  double duration_s = 0;
  if (args->has("duration") && !parse_seconds(args->get("duration"), "--duration", duration_s)) return 2;

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  dds::Participant participant(dds::ParticipantOptions::from_env("comuros-record"));
  const std::string file = args->positional().front();
  auto recorder = record::Recorder::start(participant, *topics, file);
  if (!recorder) {
    std::fprintf(stderr, "comuros record: %s\n", recorder.error().message.c_str());
    return 1;
  }
  std::fprintf(stderr, "comuros record: recording %zu topics on COMUROS_DOMAIN=%d COMUROS_PARTITION='%s' to %s (%s)\n",
               topics->size(), participant.options().domain_id, participant.options().partition.c_str(), file.c_str(),
               duration_s > 0 ? ("for " + args->get("duration") + " s").c_str() : "Ctrl-C stops");
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(duration_s * 1000));
  while (!stop && (duration_s <= 0 || std::chrono::steady_clock::now() < until)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const auto counts = (*recorder)->counts();
  const std::string error = (*recorder)->error();
  const size_t samples = (*recorder)->samples();
  recorder->reset();
  std::string summary;
  for (const auto& [topic, count] : counts) summary += (summary.empty() ? "" : ", ") + topic + ": " + std::to_string(count);
  std::fprintf(stderr, "comuros record: %zu samples in %s%s%s\n", samples, file.c_str(),
               summary.empty() ? "" : (" (" + summary + ")").c_str(), error.empty() ? "" : ("; error: " + error).c_str());
  return error.empty() ? 0 : 1;
}

}  // namespace

const bool record_registered = register_command(
    "record", {"record FILE (--topics TOPIC,... | --all) [--duration S]",
               "record DDS topics (CDR samples with receive times, Protobuf-framed) for comuros play", record_command});

}  // namespace comuros::cli
