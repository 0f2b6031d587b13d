// The benchmark's way to a model: the gateway's Router in this process (as
// `comuros llm ask` does), with the gateway configuration's keys, retries,
// prices and audit log, and one model for the planner route. Going through
// the Router rather than a bare provider gives the structured-output ladder,
// retries and the token and cost accounting the report totals.
#pragma once

#include <string>

#include "comuros/expected.h"
#include "comuros/task_manager/brain.h"

namespace comuros::evaluation {

struct ModelAskOptions {
  std::string llm = "builtin";  // model spec: builtin | openai:MODEL@URL | ollama:MODEL@URL
  std::string config_file;      // "" = <COMUROS_HOME>/deploy/llm.json
  std::string audit_log;        // "" = the configuration's; "-" = none
};

// Thread-safe. The response cache is off: repeats must ask the model again.
Expected<task_manager::Planner::Ask> model_ask(const ModelAskOptions& options);

}  // namespace comuros::evaluation
