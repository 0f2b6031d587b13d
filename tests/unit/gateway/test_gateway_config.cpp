#include <gtest/gtest.h>

#include <filesystem>

#include "comuros/gateway/gateway_config.h"

namespace comuros::gateway {
namespace {

using nlohmann::json;

Expected<GatewayConfig> parse(const std::string& text) { return parse_gateway_config(json::parse(text), "llm.json"); }

TEST(GatewayConfig, TheShippedFileLoadsWithKeysFromTheEnvironmentOnly) {
  auto config = load_gateway_config(std::filesystem::path(COMUROS_SOURCE_DIR) / "deploy" / "llm.json");
  ASSERT_TRUE(config) << config.error().message;
  EXPECT_EQ(config->routes.chain("planner")->front().provider, "builtin");
  bool xai = false;
  for (const ApiKeyRule& rule : config->api_keys) {
    EXPECT_EQ(rule.env.find("sk-"), std::string::npos);
    if (rule.base_url_prefix == "https://api.x.ai") xai = rule.env == "XAI_API_KEY";
  }
  EXPECT_TRUE(xai);
  EXPECT_GT(config->prices.count("grok-3"), 0u);
}

TEST(GatewayConfig, DefaultsWhenOnlyRoutesAreGiven) {
  auto config = parse(R"({"routes": {"planner": {"models": ["builtin"]}}})");
  ASSERT_TRUE(config) << config.error().message;
  EXPECT_EQ(config->retry.max_attempts, 4);
  EXPECT_EQ(config->repair_rounds, 1);
  EXPECT_FALSE(config->cache.enabled);
  EXPECT_TRUE(config->audit_log.empty());
  EXPECT_EQ(config->api_keys.size(), 3u);
  EXPECT_EQ(config->openai_base_url, "https://api.openai.com/v1");
}

TEST(GatewayConfig, EverySectionIsRead) {
  auto config = parse(R"({
    "routes": {"planner": {"models": ["openai:grok-3@https://api.x.ai/v1"]}},
    "defaults": {"openai_base_url": "http://127.0.0.1:8080/v1/", "ollama_base_url": "http://gpu-box:11434"},
    "api_keys": [{"base_url_prefix": "http://127.0.0.1", "env": "LOCAL_KEY"}],
    "http": {"connect_timeout_s": 1, "read_timeout_s": 30},
    "retry": {"max_attempts": 2, "initial_backoff_s": 0.1, "max_backoff_s": 1, "jitter": 0, "max_retry_after_s": 5},
    "cooldown": {"after_failures": 2, "seconds": 10},
    "cache": {"enabled": true, "max_entries": 8, "ttl_s": 60, "nonzero_temperature": true},
    "structured_output": {"repair_rounds": 0, "strict": false},
    "workers": 3, "malloc_arenas": 4, "audit_log": "/tmp/audit.jsonl",
    "prices_per_million_tokens": {"grok-3": {"prompt": 3, "completion": 15}}})");
  ASSERT_TRUE(config) << config.error().message;
  EXPECT_EQ(config->openai_base_url, "http://127.0.0.1:8080/v1") << "trailing slash dropped";
  EXPECT_EQ(config->api_keys.size(), 1u);
  EXPECT_EQ(config->api_keys[0].env, "LOCAL_KEY");
  EXPECT_DOUBLE_EQ(config->http.read_timeout_s, 30);
  EXPECT_EQ(config->retry.max_attempts, 2);
  EXPECT_EQ(config->cooldown.after_failures, 2);
  EXPECT_TRUE(config->cache.nonzero_temperature);
  EXPECT_EQ(config->repair_rounds, 0);
  EXPECT_FALSE(config->strict_schema);
  EXPECT_EQ(config->workers, 3u);
  EXPECT_EQ(config->malloc_arenas, 4);
  EXPECT_DOUBLE_EQ(config->prices.at("grok-3").completion_per_million, 15);
}

TEST(GatewayConfig, MistakesAreNamedWithTheirPlace) {
  const auto error = [](const std::string& text) {
    auto config = parse(text);
    return config ? std::string("accepted") : config.error().message;
  };
  const std::string routes = R"("routes": {"planner": {"models": ["builtin"]}})";
  EXPECT_NE(error("{" + routes + R"(, "retires": {}})").find("llm.json: retires: unknown key"), std::string::npos)
      << error("{" + routes + R"(, "retires": {}})");
  EXPECT_NE(error("{" + routes + R"(, "retry": {"max_attempts": 0}})").find("llm.json: retry.max_attempts: must be an integer in [1, 20]"),
            std::string::npos);
  EXPECT_NE(error("{" + routes + R"(, "http": {"read_timeout_s": "fast"}})").find("http.read_timeout_s"), std::string::npos);
  EXPECT_NE(error("{" + routes + R"(, "api_keys": [{"base_url_prefix": "https://x", "env": "sk-abc123"}]})")
                .find("looks like a key itself"),
            std::string::npos);
  EXPECT_NE(error("{" + routes + R"(, "defaults": {"openai_base_url": "api.openai.com"}})").find("must start with http"),
            std::string::npos);
  EXPECT_NE(error("{" + routes + R"(, "prices_per_million_tokens": {"m": {"input": 1}}})").find("prices_per_million_tokens.m.input"),
            std::string::npos);
  EXPECT_NE(error(R"({"workers": 2})").find("routes: missing"), std::string::npos);
  EXPECT_NE(error("{" + routes + R"(, "malloc_arenas": -1})").find("malloc_arenas: must be an integer in [0, 64]"),
            std::string::npos);
}

}  // namespace
}  // namespace comuros::gateway
