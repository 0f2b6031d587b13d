// comuros-world-sim --scenario SPEC [--snapshot FILE] [--idle-state-s S]: the simulated world of one scenario.
// --snapshot: start from FILE when it exists (a restart after a crash) and keep it up to date.
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include <spdlog/spdlog.h>

#include "comuros/clock.h"
#include "comuros/errors.h"
#include "comuros/scenario/scenario.h"
#include "comuros/service/args.h"
#include "comuros/service/service.h"
#include "comuros/world/node.h"

namespace {

constexpr const char* kUsage =
    "usage: comuros-world-sim --scenario SPEC [--snapshot FILE] [--idle-state-s S]\n"
    "  --scenario      scenario folder, scenario.json or name\n"
    "  --snapshot      where the world keeps its state across restarts\n"
    "  --idle-state-s  wall seconds between world states while nothing happens (default 1; 0.01 to 60)";

int body(int argc, char** argv) {
  using namespace comuros;
  auto args = service::Args::parse(argc, argv, {"scenario", "snapshot", "idle-state-s"});
  if (!args) throw ConfigError(args.error().message + "\n" + kUsage);
  if (!args->has("scenario")) throw ConfigError(std::string("--scenario is required\n") + kUsage);
  auto loaded = scenario::load(args->get("scenario"));
  if (!loaded) throw ConfigError(loaded.error().message);
  // COMUROS_TIME_SCALE wins over the scenario's time_scale, so every process agrees.
  const double scale = std::getenv("COMUROS_TIME_SCALE") != nullptr ? SimClock::from_env().scale()
                                                                     : loaded->time_scale;
  double idle_state_s = 1.0;
  try {
    idle_state_s = std::stod(args->get("idle-state-s", "1"));
  } catch (const std::exception&) {
    throw ConfigError("--idle-state-s '" + args->get("idle-state-s") + "' is not a number\n" + kUsage);
  }
  if (!(idle_state_s >= 0.01 && idle_state_s <= 60.0)) {
    throw ConfigError("--idle-state-s " + args->get("idle-state-s") + ": must be between 0.01 and 60 s\n" + kUsage);
  }
  service::Service svc("world-sim", "world-sim");
  world::WorldNode node(svc.participant(), *loaded, scale, args->get("snapshot", ""),
                        std::chrono::milliseconds(static_cast<int64_t>(idle_state_s * 1000.0)));
  spdlog::info("world {} running: {} robots, {} objects, time scale {}", loaded->name, loaded->robots.size(),
               loaded->objects.size(), scale);
  svc.announce("ready", loaded->name);
  svc.wait_for_stop();
  svc.announce("stopping");
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return comuros::service::run_main("world-sim", body, argc, argv); }
