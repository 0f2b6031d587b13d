#include "comuros/gateway/gateway_config.h"

#include <unistd.h>

#include <set>

#include "comuros/json_file.h"
#include "comuros/text.h"

namespace comuros::gateway {

using nlohmann::json;

std::vector<ApiKeyRule> default_api_key_rules() {
  return {{"https://api.openai.com", "OPENAI_API_KEY"},
          {"https://api.x.ai", "XAI_API_KEY"},
          {"https://api.deepseek.com", "DEEPSEEK_API_KEY"}};
}

namespace {

// Reads the members of one JSON object, each checked for type and range;
// the first problem is kept and reported with its place.
class Section {
 public:
  Section(const json& node, std::string place, std::set<std::string> known)
      : node_(node), place_(std::move(place)) {
    if (!node_.is_object()) {
      fail(place_ + ": must be an object");
      return;
    }
    for (const auto& [key, value] : node_.items()) {
      if (known.count(key) == 0) {
        std::vector<std::string> names(known.begin(), known.end());
        fail(place_ + "." + key + ": unknown key (known: " + text::join(names, ", ") + ")");
        return;
      }
    }
  }

  void number(const char* key, double& out, double min, double max) {
    if (!ok() || !node_.contains(key)) return;
    const json& value = node_[key];
    if (!value.is_number() || value.get<double>() < min || value.get<double>() > max) {
      fail(place_ + "." + key + ": must be a number in [" + text_of(min) + ", " + text_of(max) + "], got " + value.dump());
      return;
    }
    out = value.get<double>();
  }
  template <typename Int>
  void integer(const char* key, Int& out, int64_t min, int64_t max) {
    if (!ok() || !node_.contains(key)) return;
    const json& value = node_[key];
    if (!value.is_number_integer() || value.get<int64_t>() < min || value.get<int64_t>() > max) {
      fail(place_ + "." + key + ": must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
           "], got " + value.dump());
      return;
    }
    out = static_cast<Int>(value.get<int64_t>());
  }
  void boolean(const char* key, bool& out) {
    if (!ok() || !node_.contains(key)) return;
    if (!node_[key].is_boolean()) {
      fail(place_ + "." + key + ": must be true or false, got " + node_[key].dump());
      return;
    }
    out = node_[key].get<bool>();
  }
  void string(const char* key, std::string& out, bool url = false) {
    if (!ok() || !node_.contains(key)) return;
    if (!node_[key].is_string()) {
      fail(place_ + "." + key + ": must be a string, got " + node_[key].dump());
      return;
    }
    out = node_[key].get<std::string>();
    if (url && !text::starts_with(out, "http://") && !text::starts_with(out, "https://")) {
      fail(place_ + "." + key + ": must start with http:// or https://, got \"" + out + "\"");
    }
  }
  bool has(const char* key) const { return ok() && node_.contains(key); }
  const json& at(const char* key) const { return node_.at(key); }
  std::string place(const std::string& key) const { return place_ + "." + key; }

  void fail(std::string message) {
    if (error_.empty()) error_ = std::move(message);
  }
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

 private:
  static std::string text_of(double value) {
    std::string out = std::to_string(value);
    while (out.size() > 1 && out.back() == '0') out.pop_back();
    if (!out.empty() && out.back() == '.') out.pop_back();
    return out;
  }
  const json& node_;
  std::string place_;
  std::string error_;
};

std::string strip_trailing_slash(std::string url) {
  while (!url.empty() && url.back() == '/') url.pop_back();
  return url;
}

}  // namespace

Expected<GatewayConfig> parse_gateway_config(const json& root, const std::string& where) {
  GatewayConfig config;
  auto routes = parse_routes(root, where);
  if (!routes) return routes.error();
  config.routes = std::move(*routes);

  Section top(root, where + ": ",
              {"routes", "defaults", "api_keys", "http", "retry", "cooldown", "cache", "structured_output", "workers",
               "malloc_arenas", "audit_log", "prices_per_million_tokens"});
  top.integer("workers", config.workers, 1, 256);
  top.integer("malloc_arenas", config.malloc_arenas, 0, 64);
  top.string("audit_log", config.audit_log);
  if (top.has("defaults")) {
    Section defaults(top.at("defaults"), where + ": defaults", {"openai_base_url", "ollama_base_url"});
    defaults.string("openai_base_url", config.openai_base_url, true);
    defaults.string("ollama_base_url", config.ollama_base_url, true);
    if (!defaults.ok()) top.fail(defaults.error());
  }
  if (top.has("api_keys")) {
    const json& rules = top.at("api_keys");
    if (!rules.is_array()) {
      top.fail(where + ": api_keys: must be a list of {base_url_prefix, env}");
    } else {
      config.api_keys.clear();
      for (size_t i = 0; i < rules.size() && top.ok(); ++i) {
        const std::string place = where + ": api_keys[" + std::to_string(i) + "]";
        Section rule(rules[i], place, {"base_url_prefix", "env"});
        ApiKeyRule parsed;
        rule.string("base_url_prefix", parsed.base_url_prefix, true);
        rule.string("env", parsed.env);
        if (rule.ok() && (parsed.base_url_prefix.empty() || parsed.env.empty())) {
          rule.fail(place + ": needs both base_url_prefix and env (the NAME of the variable, never the key)");
        }
        if (rule.ok() && text::starts_with(parsed.env, "sk-")) {
          rule.fail(place + ".env: looks like a key itself; write the name of an environment variable instead");
        }
        if (!rule.ok()) top.fail(rule.error());
        config.api_keys.push_back(parsed);
      }
    }
  }
  if (top.has("http")) {
    Section http(top.at("http"), where + ": http", {"connect_timeout_s", "read_timeout_s"});
    http.number("connect_timeout_s", config.http.connect_timeout_s, 0.05, 600);
    http.number("read_timeout_s", config.http.read_timeout_s, 0.05, 3600);
    if (!http.ok()) top.fail(http.error());
  }
  if (top.has("retry")) {
    Section retry(top.at("retry"), where + ": retry",
                  {"max_attempts", "initial_backoff_s", "max_backoff_s", "jitter", "max_retry_after_s"});
    retry.integer("max_attempts", config.retry.max_attempts, 1, 20);
    retry.number("initial_backoff_s", config.retry.initial_backoff_s, 0, 600);
    retry.number("max_backoff_s", config.retry.max_backoff_s, 0, 3600);
    retry.number("jitter", config.retry.jitter, 0, 1);
    retry.number("max_retry_after_s", config.retry.max_retry_after_s, 0, 3600);
    if (!retry.ok()) top.fail(retry.error());
  }
  if (top.has("cooldown")) {
    Section cooldown(top.at("cooldown"), where + ": cooldown", {"after_failures", "seconds"});
    cooldown.integer("after_failures", config.cooldown.after_failures, 1, 1000);
    cooldown.number("seconds", config.cooldown.seconds, 0, 86400);
    if (!cooldown.ok()) top.fail(cooldown.error());
  }
  if (top.has("cache")) {
    Section cache(top.at("cache"), where + ": cache", {"enabled", "max_entries", "ttl_s", "nonzero_temperature"});
    cache.boolean("enabled", config.cache.enabled);
    cache.integer("max_entries", config.cache.max_entries, 1, 1000000);
    cache.number("ttl_s", config.cache.ttl_s, 0, 1e9);
    cache.boolean("nonzero_temperature", config.cache.nonzero_temperature);
    if (!cache.ok()) top.fail(cache.error());
  }
  if (top.has("structured_output")) {
    Section output(top.at("structured_output"), where + ": structured_output", {"repair_rounds", "strict"});
    output.integer("repair_rounds", config.repair_rounds, 0, 5);
    output.boolean("strict", config.strict_schema);
    if (!output.ok()) top.fail(output.error());
  }
  if (top.has("prices_per_million_tokens")) {
    const json& prices = top.at("prices_per_million_tokens");
    if (!prices.is_object()) {
      top.fail(where + ": prices_per_million_tokens: must be an object model -> {prompt, completion}");
    } else {
      for (const auto& [model, node] : prices.items()) {
        Section price(node, where + ": prices_per_million_tokens." + model, {"prompt", "completion"});
        Price parsed;
        price.number("prompt", parsed.prompt_per_million, 0, 1e6);
        price.number("completion", parsed.completion_per_million, 0, 1e6);
        if (!price.ok()) top.fail(price.error());
        config.prices[model] = parsed;
      }
    }
  }
  if (!top.ok()) {
    std::string message = top.error();
    // "FILE: .key" reads better as "FILE: key".
    if (auto pos = message.find(": ."); pos != std::string::npos) message.erase(pos + 2, 1);
    return make_error(ErrorCode::kInvalidArgument, message);
  }
  for (const auto& [name, value] : {std::pair<std::string, std::string>{"{uid}", std::to_string(getuid())},
                                    std::pair<std::string, std::string>{"{pid}", std::to_string(getpid())}}) {
    for (size_t at = config.audit_log.find(name); at != std::string::npos; at = config.audit_log.find(name)) {
      config.audit_log.replace(at, name.size(), value);
    }
  }
  config.openai_base_url = strip_trailing_slash(config.openai_base_url);
  config.ollama_base_url = strip_trailing_slash(config.ollama_base_url);
  return config;
}

Expected<GatewayConfig> load_gateway_config(const std::filesystem::path& file) {
  auto root = read_json_file(file);
  if (!root) return root.error();
  return parse_gateway_config(*root, file.string());
}

}  // namespace comuros::gateway
