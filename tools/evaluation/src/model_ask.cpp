#include "comuros/evaluation/model_ask.h"

#include <memory>

#include "comuros/clock.h"
#include "comuros/gateway/gateway_config.h"
#include "comuros/gateway/model_spec.h"
#include "comuros/gateway/provider_factory.h"
#include "comuros/gateway/router.h"
#include "comuros/gateway/routes.h"
#include "comuros/ids.h"
#include "comuros/paths.h"

namespace comuros::evaluation {

Expected<task_manager::Planner::Ask> model_ask(const ModelAskOptions& options) {
  const std::string file = options.config_file.empty() ? (home_dir() / "deploy" / "llm.json").string() : options.config_file;
  auto config = gateway::load_gateway_config(file);
  if (!config) return config.error();
  auto spec = gateway::parse_model_spec(options.llm);
  if (!spec) return make_error(spec.error().code, "--llm " + options.llm + ": " + spec.error().message);
  // Fails early (naming the variable) when the model's API key is not set.
  auto factory = gateway::make_provider_factory(*config);
  if (auto probe = factory(*spec); !probe) return make_error(probe.error().code, "--llm " + options.llm + ": " + probe.error().message);
  config->routes = gateway::single_model_routes(*spec);
  config->cache.enabled = false;
  if (options.audit_log == "-") config->audit_log.clear();
  else if (!options.audit_log.empty()) config->audit_log = options.audit_log;
  std::shared_ptr<gateway::Router> router;
  try {
    router = std::make_shared<gateway::Router>(*config, factory);
  } catch (const std::exception& error) {
    return make_error(ErrorCode::kInvalidArgument, file + ": " + error.what());
  }
  return task_manager::Planner::Ask([router](const LlmRequest& request) -> Expected<LlmReply> {
    LlmRequest call = request;
    call.header().client_id("comuros-bench");
    call.header().request_id(unique_id("bench"));
    if (call.header().deadline_unix_s() <= 0.0) call.header().deadline_unix_s(wall_now_s() + 180.0);
    return router->handle(call);
  });
}

}  // namespace comuros::evaluation
