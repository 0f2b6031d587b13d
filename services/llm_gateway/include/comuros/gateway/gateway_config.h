// The gateway's configuration file (deploy/llm.json): routes plus how to
// reach providers (API key variables, timeouts, retries, cool-down), the
// response cache, the audit log and prices. Every key is optional except
// `routes`; unknown keys are errors (a typo must not be silently ignored).
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "comuros/expected.h"
#include "comuros/gateway/routes.h"

namespace comuros::gateway {

struct HttpSettings {
  double connect_timeout_s = 5.0;
  double read_timeout_s = 30.0;  // longest silence while waiting for bytes of a reply (below callers' 60 s deadlines: a retry must fit)
};

struct RetrySettings {
  int max_attempts = 4;             // per provider and request, first attempt included
  double initial_backoff_s = 0.5;   // doubles per retry ...
  double max_backoff_s = 8.0;       // ... up to this
  double jitter = 0.5;              // each delay is reduced by a random fraction in [0, jitter)
  double max_retry_after_s = 30.0;  // a longer Retry-After moves on to the next model instead
};

struct CooldownSettings {
  int after_failures = 3;  // consecutive "unreachable" failures ...
  double seconds = 30.0;   // ... skip the model for this long
};

struct CacheSettings {
  bool enabled = false;
  size_t max_entries = 256;
  double ttl_s = 3600.0;
  bool nonzero_temperature = false;  // also cache requests with temperature > 0
};

struct Price {
  double prompt_per_million = 0.0;  // USD per million prompt tokens
  double completion_per_million = 0.0;
};

// Requests to a base URL starting with `base_url_prefix` carry the key from
// environment variable `env` (first matching rule wins).
struct ApiKeyRule {
  std::string base_url_prefix;
  std::string env;
};

std::vector<ApiKeyRule> default_api_key_rules();  // OpenAI, xAI, DeepSeek

struct GatewayConfig {
  RouteTable routes;
  std::string openai_base_url = "https://api.openai.com/v1";  // for `openai:MODEL` without @URL
  std::string ollama_base_url = "http://127.0.0.1:11434";     // for `ollama:MODEL` without @URL
  std::vector<ApiKeyRule> api_keys = default_api_key_rules();
  HttpSettings http;
  RetrySettings retry;
  CooldownSettings cooldown;
  CacheSettings cache;
  int repair_rounds = 1;  // re-asks after a reply that does not match the schema
  bool strict_schema = true;  // json_schema.strict for OpenAI-style providers
  size_t workers = 32;    // requests handled at the same time (32 concurrent slow calls take one call's time)
  // glibc malloc arenas of the process (0 = glibc's default, 8 per core). Each
  // worker thread otherwise gets its own arena, which keeps freed memory: a
  // 10-minute soak grew the gateway's RSS by 17 % with the default, 3.5 % with 2.
  int malloc_arenas = 2;
  std::string audit_log;  // JSON-lines file of every exchange; "" = none; {uid} and {pid} are filled in
  std::map<std::string, Price> prices;  // by model name as configured
};

Expected<GatewayConfig> parse_gateway_config(const nlohmann::json& root, const std::string& where);
Expected<GatewayConfig> load_gateway_config(const std::filesystem::path& file);

}  // namespace comuros::gateway
