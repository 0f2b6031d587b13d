// comuros-llm-gateway [--config FILE] [--llm SPEC] [--audit FILE]
// The only process that talks to LLM providers. The configuration (routes,
// API key variables, timeouts, retries, cache, audit log, prices) is
// deploy/llm.json unless --config (or its old name --routes) says otherwise;
// --llm SPEC puts one model on every route, --audit FILE moves the audit log.
#include <malloc.h>
#include <spdlog/spdlog.h>

#include "comuros/gateway/gateway.h"
#include "comuros/paths.h"
#include "comuros/service/args.h"
#include "comuros/service/service.h"

namespace {

int gateway_main(int argc, char** argv) {
  using namespace comuros;
  auto args = service::Args::parse(argc, argv, {"llm", "routes", "config", "audit"});
  if (!args) throw ConfigError(args.error().message);
  const std::string file =
      args->get("config", args->get("routes", (home_dir() / "deploy" / "llm.json").string()));
  auto config = gateway::load_gateway_config(file);
  if (!config) throw ConfigError(config.error().message);
  if (args->has("llm")) {
    auto spec = gateway::parse_model_spec(args->get("llm"));
    if (!spec) throw ConfigError("--llm: " + spec.error().message);
    config->routes = gateway::single_model_routes(*spec);
  }
  if (args->has("audit")) config->audit_log = args->get("audit");
  // Before any worker thread exists (docs/llm-gateway.md, "Memory").
  if (config->malloc_arenas > 0 && mallopt(M_ARENA_MAX, config->malloc_arenas) != 1) {
    spdlog::warn("malloc_arenas {}: glibc refused M_ARENA_MAX; the default arenas stay", config->malloc_arenas);
  }
  service::Service service("llm-gateway", "llm-gateway");
  gateway::Gateway gateway(service.participant(), *config);
  std::string models;
  for (const auto& [route, chain] : config->routes.chains) {
    models += (models.empty() ? "" : ", ") + route + " ->";
    for (const auto& spec : chain) models += " " + spec.to_string();
  }
  spdlog::info("serving routes: {}; audit log: {}", models, config->audit_log.empty() ? "off" : config->audit_log);
  service.announce("ready");
  service.wait_for_stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return comuros::service::run_main("llm-gateway", gateway_main, argc, argv); }
