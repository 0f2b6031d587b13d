// comuros launch FILE [--only a,b] [--env K=V]... [--no-color]: run a Docker
// Compose file's services as local processes (no Docker needed), with the
// same command, environment, depends_on and restart policies. Ctrl-C stops
// everything; a second Ctrl-C kills what is left.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>

#include "command.h"
#include "comuros/launch/compose.h"
#include "comuros/launch/dotenv.h"
#include "comuros/launch/supervisor.h"
#include "comuros/process/process_group.h"
#include "comuros/service/args.h"
#include "comuros/text.h"

namespace comuros::cli {

namespace {

constexpr const char* kUsage =
    "usage: comuros launch FILE [--only SERVICE,...] [--env KEY=VALUE]... [--no-color] [--max-restarts N]";

std::atomic<int> stop_requests{0};
void on_signal(int) { stop_requests.fetch_add(1); }

int fail_usage(const std::string& what) {
  std::fprintf(stderr, "comuros launch: %s\n%s\n", what.c_str(), kUsage);
  return 2;
}

int launch_command(int argc, char** argv) {
  auto args = service::Args::parse(argc, argv, {"only", "env", "no-color!", "max-restarts"}, 2);
  if (!args) return fail_usage(args.error().message);
  if (args->positional().size() != 1) return fail_usage("give exactly one compose file (e.g. deploy/compose.yaml)");
  const std::filesystem::path file = args->positional().front();

  std::map<std::string, std::string> overrides;
  for (const std::string& item : args->values("env")) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || !launch::valid_variable_name(item.substr(0, eq))) {
      return fail_usage("--env '" + item + "': use --env KEY=VALUE (KEY: letters, digits, _)");
    }
    overrides[item.substr(0, eq)] = item.substr(eq + 1);
  }
  launch::LaunchOptions options;
  for (const std::string& list : args->values("only")) {
    for (const std::string& name : text::split(list, ',')) {
      if (!text::trim(name).empty()) options.only.push_back(text::trim(name));
    }
  }
  if (args->has("max-restarts")) {
    const std::string text = args->get("max-restarts");
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 4) {
      return fail_usage("--max-restarts '" + text + "': give a whole number of restarts in a row (e.g. 5)");
    }
    options.limits.max_restarts = std::stoi(text);
  }
  options.bin_dir = process::executable_dir();
  options.color = !args->has("no-color") && std::getenv("NO_COLOR") == nullptr && isatty(STDOUT_FILENO) != 0;

  auto variables = launch::Variables::for_compose_file(file, overrides);
  if (!variables) {
    std::fprintf(stderr, "comuros launch: %s\n", variables.error().message.c_str());
    return 2;
  }
  auto project = launch::load_compose(file, *variables);
  if (!project) {
    std::fprintf(stderr, "comuros launch: %s\n", project.error().message.c_str());
    return 2;
  }
  launch::Supervisor supervisor(std::move(*project), std::move(*variables), options, stdout, stderr);
  if (Status prepared = supervisor.prepare(); !prepared) {
    std::fprintf(stderr, "comuros launch: %s\n", prepared.error().message.c_str());
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return supervisor.run(stop_requests);
}

}  // namespace

const bool launch_registered = register_command(
    "launch", {"launch FILE [--only SERVICE,...] [--env KEY=VALUE]... [--no-color] [--max-restarts N]",
               "run a Docker Compose file's services as local processes: depends_on order, restart policies, "
               "prefixed logs; Ctrl-C stops all (docs/deployment.md)",
               launch_command});

}  // namespace comuros::cli
