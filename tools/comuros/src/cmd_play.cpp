// comuros play FILE [--rate X] [--loop] [--settle S]: republish a recording
// made by `comuros record` with its original timing, into the domain and
// partition of this environment (COMUROS_DOMAIN/COMUROS_PARTITION).
#include <atomic>
#include <csignal>
#include <cstdio>

#include "command.h"
#include "comuros/dds/participant.h"
#include "comuros/record/player.h"
#include "comuros/service/args.h"
#include "live_system.h"

namespace comuros::cli {

namespace {

constexpr const char* kUsage = "usage: comuros play FILE [--rate X] [--loop] [--settle S]";

std::atomic<bool> stop{false};
void on_signal(int) { stop = true; }

int play_command(int argc, char** argv) {
  auto args = service::Args::parse(argc, argv, {"rate", "loop!", "settle"}, 2);
  if (!args || args->positional().size() != 1) {
    std::fprintf(stderr, "comuros play: %s\n%s\n", args ? "give exactly one recording FILE" : args.error().message.c_str(), kUsage);
    return 2;
  }
  record::PlayOptions options;
  options.loop = args->has("loop");
  if (args->has("rate")) {
    const std::string text = args->get("rate");
    char* end = nullptr;
    options.rate = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(options.rate > 0) || options.rate > 1000) {
      std::fprintf(stderr, "comuros play: --rate '%s': give a speed factor in (0, 1000], e.g. 2 for twice as fast\n", text.c_str());
      return 2;
    }
  }
  if (args->has("settle")) {
    double settle_s = 0;
    if (!parse_seconds(args->get("settle"), "--settle", settle_s)) return 2;
    options.settle = std::chrono::milliseconds(static_cast<int64_t>(settle_s * 1000));
  }
  const std::string file = args->positional().front();
  auto recording = record::read_recording(file);
  if (!recording) {
    std::fprintf(stderr, "comuros play: %s\n", recording.error().message.c_str());
    return 1;
  }
  if (!recording->warning.empty()) std::fprintf(stderr, "comuros play: warning: %s\n", recording->warning.c_str());
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  dds::Participant participant(dds::ParticipantOptions::from_env("comuros-play"));
  auto played = record::play(participant, *recording, options, [] { return stop.load(); });
  if (!played) {
    std::fprintf(stderr, "comuros play: %s\n", played.error().message.c_str());
    return 1;
  }
  std::fprintf(stderr, "comuros play: %zu samples published in %.2f s (%zu rounds) on COMUROS_DOMAIN=%d COMUROS_PARTITION='%s'\n",
               played->published, static_cast<double>(played->elapsed.count()) / 1000.0, played->rounds,
               participant.options().domain_id, participant.options().partition.c_str());
  return 0;
}

}  // namespace

const bool play_registered = register_command(
    "play", {"play FILE [--rate X] [--loop] [--settle S]",
             "republish a comuros record file with its original timing (into this COMUROS_DOMAIN/PARTITION)", play_command});

}  // namespace comuros::cli
