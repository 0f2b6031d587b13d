// comuros-robot-agent --scenario SPEC --robot NAME [--code-timeout-ms N]
//   [--driver-timeout-ms N] [--memory-mib N] [--instruction-budget N] [--program-timeout-s N]
//   [--moving-state-ms N]
// One robot's agent: task assignments in, LLM-written Lua programs run in a
// sandbox against the robot's driver, honest task status out.
#include <cstdio>
#include <string>

#include <spdlog/spdlog.h>

#include "comuros/agent/dds_agent.h"
#include "comuros/scenario/scenario.h"
#include "comuros/service/args.h"
#include "comuros/service/service.h"

namespace {

constexpr const char* kUsage =
    "usage: comuros-robot-agent --scenario SPEC --robot NAME [--code-timeout-ms N] [--driver-timeout-ms N]\n"
    "       [--memory-mib N] [--instruction-budget N] [--program-timeout-s N] [--moving-state-ms N]\n"
    "  --moving-state-ms  a moving robot's state (only its pose new) at most this often (default 0 = every one)";

bool parse_number(const std::string& text, long long min, long long max, long long& value) {
  try {
    std::size_t used = 0;
    value = std::stoll(text, &used);
    return used == text.size() && value >= min && value <= max;
  } catch (...) {
    return false;
  }
}

int body(int argc, char** argv) {
  using namespace comuros;
  auto args = service::Args::parse(argc, argv,
                                   {"scenario", "robot", "code-timeout-ms", "driver-timeout-ms", "memory-mib",
                                    "instruction-budget", "program-timeout-s", "moving-state-ms", "help!"});
  if (!args) {
    std::fprintf(stderr, "comuros-robot-agent: %s\n%s\n", args.error().message.c_str(), kUsage);
    return 2;
  }
  if (args->has("help")) {
    std::printf("%s\n", kUsage);
    return 0;
  }
  if (!args->has("scenario") || !args->has("robot")) {
    std::fprintf(stderr, "comuros-robot-agent: --scenario and --robot are required\n%s\n", kUsage);
    return 2;
  }
  struct NumberOption {
    const char* name;
    long long fallback, min, max;
    long long value;
  };
  NumberOption options[] = {{"code-timeout-ms", 20000, 100, 600000, 0},
                            {"driver-timeout-ms", 120000, 100, 3600000, 0},
                            {"memory-mib", 8, 1, 1024, 0},
                            {"instruction-budget", 200000000, 1000, 100000000000LL, 0},
                            {"program-timeout-s", 1800, 1, 86400, 0},
                            {"moving-state-ms", 0, 0, 10000, 0}};
  for (NumberOption& option : options) {
    option.value = option.fallback;
    if (args->has(option.name) &&
        !parse_number(args->get(option.name), option.min, option.max, option.value)) {
      std::fprintf(stderr, "comuros-robot-agent: --%s must be an integer in [%lld, %lld], got \"%s\"\n", option.name,
                   option.min, option.max, args->get(option.name).c_str());
      return 2;
    }
  }
  const std::string robot = args->get("robot");
  auto loaded = scenario::load(args->get("scenario"));
  if (!loaded) {
    std::fprintf(stderr, "comuros-robot-agent: %s\n", loaded.error().message.c_str());
    return 1;
  }
  auto profile = agent::make_profile(*loaded, robot);
  if (!profile) {
    std::fprintf(stderr, "comuros-robot-agent: %s\n", profile.error().message.c_str());
    return 1;
  }
  agent::AgentConfig config;
  config.robot = std::move(*profile);
  config.world = agent::world_context(*loaded);
  config.limits.memory_bytes = static_cast<std::size_t>(options[2].value) * 1024u * 1024u;
  config.limits.instruction_budget = static_cast<uint64_t>(options[3].value);
  config.limits.wall_timeout = std::chrono::seconds(options[4].value);
  config.moving_state_period = std::chrono::milliseconds(options[5].value);
  agent::DdsAgentOptions dds_options;
  dds_options.code_timeout = std::chrono::milliseconds(options[0].value);
  dds_options.driver_timeout = std::chrono::milliseconds(options[1].value);

  service::Service service("robot-agent/" + robot, "robot-agent");
  agent::DdsAgent running(service.participant(), std::move(config), dds_options);
  service.announce("ready", "robot " + robot);
  spdlog::info("robot agent for {} ready", robot);
  service.wait_for_stop();
  service.announce("stopping");
  running.stop();  // cancels a running program (and its driver goal) first
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return comuros::service::run_main("comuros-robot-agent", body, argc, argv); }
