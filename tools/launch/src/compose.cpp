#include "comuros/launch/compose.h"

#include <algorithm>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "comuros/launch/dotenv.h"
#include "comuros/launch/durations.h"
#include "comuros/launch/interpolate.h"
#include "comuros/launch/shell_words.h"

namespace comuros::launch {

namespace {

// Fields docker-compose knows that only matter to containers.
const std::set<std::string> kDockerOnlyFields{
    "build", "image", "volumes", "ports", "expose", "networks", "network_mode", "secrets", "configs",
    "container_name", "hostname", "domainname", "init", "ipc", "pid", "labels", "logging", "deploy", "user",
    "tty", "stdin_open", "cap_add", "cap_drop", "ulimits", "shm_size", "extra_hosts", "dns", "dns_search",
    "devices", "privileged", "platform", "read_only", "tmpfs", "security_opt", "sysctls", "mem_limit",
    "memswap_limit", "mem_reservation", "cpus", "cpu_shares", "cpuset", "healthcheck", "links", "external_links",
    "group_add", "isolation", "runtime", "scale", "pull_policy", "userns_mode", "cgroup_parent", "mac_address"};
const std::set<std::string> kLaunchFields{"command", "entrypoint", "environment", "env_file", "depends_on",
                                          "restart", "stop_grace_period", "stop_signal", "working_dir", "profiles"};
const std::set<std::string> kTopLevelIgnored{"version", "volumes", "networks", "secrets", "configs"};

// Builds messages "FILE:LINE: PATH: what".
class Context {
 public:
  Context(std::string where, const Variables& variables) : where_(std::move(where)), variables_(variables) {}

  Error error(const YAML::Node& node, const std::string& path, const std::string& what) const {
    std::string at = where_;
    if (node.IsDefined() && node.Mark().line >= 0) at += ":" + std::to_string(node.Mark().line + 1);
    return make_error(ErrorCode::kInvalidArgument, at + ": " + path + ": " + what);
  }

  // A scalar, interpolated. Plain YAML booleans are refused like docker-compose
  // does: `yes`/`on` silently becoming "true" is a classic compose pitfall.
  Expected<std::string> scalar(const YAML::Node& node, const std::string& path, bool allow_bool = false) {
    if (!node.IsScalar()) return error(node, path, "expected a string");
    const std::string& raw = node.Scalar();
    if (!allow_bool && node.Tag() == "?") {
      static const std::set<std::string> booleans{"true", "false", "yes", "no", "on", "off"};
      std::string lower = raw;
      std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
      if (booleans.count(lower) != 0) return error(node, path, "'" + raw + "' is a YAML boolean; quote it (\"" + raw + "\")");
    }
    auto value = interpolate(raw, [this](const std::string& name) { return variables_.get(name); }, warnings_);
    if (!value) return error(node, path, value.error().message);
    return value;
  }

  std::vector<std::string>& warnings() { return warnings_; }

 private:
  std::string where_;
  const Variables& variables_;
  std::vector<std::string> warnings_;
};

// YAML merge keys (`<<: *defaults`), which yaml-cpp 0.7 does not resolve:
// keys written in the map win over merged ones, earlier merged maps over later.
YAML::Node resolve_merges(const YAML::Node& map) {
  if (!map.IsMap() || !map["<<"]) return map;
  YAML::Node merged(YAML::NodeType::Map);
  for (const auto& item : map) {
    if (item.first.Scalar() != "<<") merged[item.first] = item.second;
  }
  std::vector<YAML::Node> sources;
  const YAML::Node base = map["<<"];
  if (base.IsMap()) {
    sources.push_back(base);
  } else if (base.IsSequence()) {
    for (const auto& element : base) sources.push_back(element);
  }
  for (const YAML::Node& source : sources) {
    const YAML::Node resolved = resolve_merges(source);
    if (!resolved.IsMap()) continue;
    for (const auto& item : resolved) {
      const YAML::Node& view = merged;  // const lookup: does not insert the key
      if (!view[item.first.Scalar()]) merged[item.first] = item.second;
    }
  }
  return merged;
}

Expected<std::vector<std::string>> words(Context& context, const YAML::Node& node, const std::string& path) {
  if (node.IsScalar()) {
    auto text = context.scalar(node, path, true);
    if (!text) return text.error();
    auto split = split_shell_words(*text);
    if (!split) return context.error(node, path, split.error().message);
    return split;
  }
  if (!node.IsSequence()) return context.error(node, path, "expected a string or a list of strings");
  std::vector<std::string> out;
  size_t index = 0;
  for (const auto& element : node) {
    auto word = context.scalar(element, path + "[" + std::to_string(index++) + "]", true);
    if (!word) return word.error();
    out.push_back(*word);
  }
  return out;
}

// `environment:` as a map (KEY: value, KEY: null) or a list ("KEY=value", "KEY").
// A key without a value passes the caller's value through, if it has one.
Status read_environment(Context& context, const Variables& variables, const YAML::Node& raw, const std::string& path,
                        std::map<std::string, std::string>& out) {
  const YAML::Node node = resolve_merges(raw);
  const auto set = [&](const std::string& key, const std::optional<std::string>& value, const YAML::Node& at,
                       const std::string& key_path) -> Status {
    if (!valid_variable_name(key)) return context.error(at, key_path, "'" + key + "' is not a variable name");
    if (value) {
      out[key] = *value;
    } else if (auto passed = variables.get(key)) {
      out[key] = *passed;
    }
    return {};
  };
  if (node.IsMap()) {
    for (const auto& item : node) {
      const std::string key = item.first.Scalar();
      const std::string key_path = path + "." + key;
      std::optional<std::string> value;
      if (!item.second.IsNull()) {
        auto text = context.scalar(item.second, key_path);
        if (!text) return text.error();
        value = *text;
      }
      if (Status ok = set(key, value, item.first, key_path); !ok) return ok;
    }
    return {};
  }
  if (!node.IsSequence()) return context.error(node, path, "expected a map (KEY: value) or a list (- KEY=value)");
  size_t index = 0;
  for (const auto& element : node) {
    const std::string element_path = path + "[" + std::to_string(index++) + "]";
    auto text = context.scalar(element, element_path, true);
    if (!text) return text.error();
    const size_t eq = text->find('=');
    const std::optional<std::string> value =
        eq == std::string::npos ? std::nullopt : std::optional<std::string>(text->substr(eq + 1));
    if (Status ok = set(text->substr(0, eq), value, element, element_path); !ok) return ok;
  }
  return {};
}

Expected<DependCondition> read_condition(Context& context, const YAML::Node& node, const std::string& path) {
  auto text = context.scalar(node, path);
  if (!text) return text.error();
  if (*text == "service_started") return DependCondition::kStarted;
  if (*text == "service_healthy") return DependCondition::kHealthy;
  if (*text == "service_completed_successfully") return DependCondition::kCompletedSuccessfully;
  return context.error(node, path, "'" + *text + "': use service_started, service_healthy or service_completed_successfully");
}

Status read_depends_on(Context& context, const YAML::Node& raw, const std::string& path, std::vector<Dependency>& out) {
  const YAML::Node node = resolve_merges(raw);
  if (node.IsSequence()) {
    size_t index = 0;
    for (const auto& element : node) {
      auto name = context.scalar(element, path + "[" + std::to_string(index++) + "]");
      if (!name) return name.error();
      out.push_back({*name, DependCondition::kStarted});
    }
    return {};
  }
  if (!node.IsMap()) return context.error(node, path, "expected a list of services or a map service: {condition: ...}");
  for (const auto& item : node) {
    const std::string name = item.first.Scalar();
    Dependency dependency{name, DependCondition::kStarted};
    const YAML::Node settings = item.second;
    if (settings.IsMap()) {
      for (const auto& field : settings) {
        if (field.first.Scalar() != "condition") {
          return context.error(field.first, path + "." + name + "." + field.first.Scalar(), "unknown field (only condition)");
        }
      }
      if (settings["condition"]) {
        auto condition = read_condition(context, settings["condition"], path + "." + name + ".condition");
        if (!condition) return condition.error();
        dependency.condition = *condition;
      }
    } else if (!settings.IsNull()) {
      return context.error(settings, path + "." + name, "expected {condition: service_started|service_healthy|...}");
    }
    out.push_back(dependency);
  }
  return {};
}

Expected<RestartPolicy> read_restart(Context& context, const YAML::Node& node, const std::string& path) {
  auto text = context.scalar(node, path, true);  // `restart: no` unquoted is common and unambiguous here
  if (!text) return text.error();
  const auto bad = [&] {
    return context.error(node, path, "'" + *text + "' is not a restart policy; use \"no\", on-failure, on-failure:N, "
                                     "always or unless-stopped");
  };
  RestartPolicy policy;
  if (*text == "no" || *text == "false") {
    policy.mode = RestartMode::kNo;
  } else if (*text == "always") {
    policy.mode = RestartMode::kAlways;
  } else if (*text == "unless-stopped") {
    policy.mode = RestartMode::kUnlessStopped;
  } else if (text->rfind("on-failure", 0) == 0) {
    policy.mode = RestartMode::kOnFailure;
    const std::string rest = text->substr(10);
    if (!rest.empty()) {
      if (rest[0] != ':' || rest.size() == 1 || rest.find_first_not_of("0123456789", 1) != std::string::npos) return bad();
      policy.max_retries = std::stoi(rest.substr(1));
    }
  } else {
    return bad();
  }
  return policy;
}

Expected<ServiceSpec> read_service(Context& context, const Variables& variables, const std::filesystem::path& directory,
                                   const std::string& name, const YAML::Node& raw, const YAML::Node& key) {
  const std::string path = "services." + name;
  if (!raw.IsMap()) return context.error(raw, path, "expected a map of service fields");
  const YAML::Node node = resolve_merges(raw);
  ServiceSpec spec;
  spec.name = name;
  spec.line = key.Mark().line + 1;
  for (const auto& item : node) {
    const std::string field = item.first.Scalar();
    if (kLaunchFields.count(field) == 0 && kDockerOnlyFields.count(field) == 0 && field.rfind("x-", 0) != 0) {
      return context.error(item.first, path + "." + field,
                           "unknown field (fields comuros launch uses: command, entrypoint, environment, env_file, "
                           "depends_on, restart, stop_grace_period, stop_signal, working_dir, profiles; Docker-only "
                           "fields such as image or volumes are ignored)");
    }
  }
  if (node["entrypoint"]) {
    auto entry = words(context, node["entrypoint"], path + ".entrypoint");
    if (!entry) return entry.error();
    spec.command = *entry;
  }
  if (node["command"]) {
    auto command = words(context, node["command"], path + ".command");
    if (!command) return command.error();
    spec.command.insert(spec.command.end(), command->begin(), command->end());
  }
  if (spec.command.empty()) {
    return context.error(key, path, "no command: comuros launch runs each service's command as a local process and "
                                    "does not know an image's default command; add command: [\"executable\", ...]");
  }
  if (node["env_file"]) {
    const YAML::Node files = node["env_file"];
    std::vector<YAML::Node> entries;
    if (files.IsSequence()) {
      for (const auto& element : files) entries.push_back(element);
    } else {
      entries.push_back(files);
    }
    for (const YAML::Node& entry : entries) {
      auto file = context.scalar(entry, path + ".env_file");
      if (!file) return file.error();
      const std::filesystem::path resolved = std::filesystem::path(*file).is_absolute() ? std::filesystem::path(*file) : directory / *file;
      auto values = read_dotenv(resolved, true);
      if (!values) return context.error(entry, path + ".env_file", values.error().message);
      spec.environment.insert(values->begin(), values->end());
    }
  }
  if (node["environment"]) {
    std::map<std::string, std::string> environment;
    if (Status ok = read_environment(context, variables, node["environment"], path + ".environment", environment); !ok) {
      return ok.error();
    }
    for (auto& [k, v] : environment) spec.environment[k] = v;  // environment wins over env_file
  }
  if (node["depends_on"]) {
    if (Status ok = read_depends_on(context, node["depends_on"], path + ".depends_on", spec.depends_on); !ok) return ok.error();
  }
  if (node["restart"]) {
    auto restart = read_restart(context, node["restart"], path + ".restart");
    if (!restart) return restart.error();
    spec.restart = *restart;
  }
  if (node["stop_grace_period"]) {
    auto text = context.scalar(node["stop_grace_period"], path + ".stop_grace_period");
    if (!text) return text.error();
    auto grace = parse_duration(*text);
    if (!grace) return context.error(node["stop_grace_period"], path + ".stop_grace_period", grace.error().message);
    spec.stop_grace_period = *grace;
  }
  if (node["stop_signal"]) {
    auto text = context.scalar(node["stop_signal"], path + ".stop_signal");
    if (!text) return text.error();
    auto signal = parse_signal(*text);
    if (!signal) return context.error(node["stop_signal"], path + ".stop_signal", signal.error().message);
    spec.stop_signal = *signal;
  }
  if (node["working_dir"]) {
    auto dir = context.scalar(node["working_dir"], path + ".working_dir");
    if (!dir) return dir.error();
    spec.working_dir = *dir;
  }
  if (node["profiles"]) {
    const YAML::Node profiles = node["profiles"];
    if (!profiles.IsSequence()) return context.error(profiles, path + ".profiles", "expected a list of profile names");
    for (const auto& element : profiles) {
      auto profile = context.scalar(element, path + ".profiles");
      if (!profile) return profile.error();
      spec.profiles.push_back(*profile);
    }
  }
  return spec;
}

// Unknown targets, self-dependencies and cycles, found before anything starts.
Status check_dependencies(const ComposeProject& project, const Context& context, const YAML::Node& services) {
  for (const ServiceSpec& spec : project.services) {
    for (const Dependency& dependency : spec.depends_on) {
      if (dependency.service == spec.name || project.find(dependency.service) == nullptr) {
        const std::string names = [&] {
          std::string all;
          for (const std::string& n : project.names()) all += (all.empty() ? "" : ", ") + n;
          return all;
        }();
        return context.error(services[spec.name], "services." + spec.name + ".depends_on",
                             dependency.service == spec.name
                                 ? std::string("a service cannot depend on itself")
                                 : "'" + dependency.service + "' is not a service of this file (services: " + names + ")");
      }
    }
  }
  // Depth-first search for a cycle, reporting it as a path.
  std::map<std::string, int> state;  // 0 new, 1 on the stack, 2 done
  std::vector<std::string> stack;
  std::string cycle;
  std::function<bool(const std::string&)> visit = [&](const std::string& name) {
    state[name] = 1;
    stack.push_back(name);
    for (const Dependency& dependency : project.find(name)->depends_on) {
      if (state[dependency.service] == 1) {
        auto from = std::find(stack.begin(), stack.end(), dependency.service);
        for (auto it = from; it != stack.end(); ++it) cycle += *it + " -> ";
        cycle += dependency.service;
        return true;
      }
      if (state[dependency.service] == 0 && visit(dependency.service)) return true;
    }
    stack.pop_back();
    state[name] = 2;
    return false;
  };
  for (const ServiceSpec& spec : project.services) {
    if (state[spec.name] == 0 && visit(spec.name)) {
      return context.error(services[spec.name], "services." + spec.name + ".depends_on", "dependency cycle: " + cycle);
    }
  }
  return {};
}

}  // namespace

const ServiceSpec* ComposeProject::find(const std::string& name) const {
  for (const ServiceSpec& spec : services) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

std::vector<std::string> ComposeProject::names() const {
  std::vector<std::string> out;
  for (const ServiceSpec& spec : services) out.push_back(spec.name);
  return out;
}

Expected<ComposeProject> parse_compose(const std::string& text, const std::string& where,
                                       const std::filesystem::path& directory, const Variables& variables) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    return make_error(ErrorCode::kInvalidArgument, where + ":" + std::to_string(error.mark.line + 1) + ":" +
                                                       std::to_string(error.mark.column + 1) + ": not valid YAML: " + error.msg);
  }
  Context context(where, variables);
  if (!root.IsMap()) return context.error(root, "(top level)", "expected a map with a services: entry");
  for (const auto& item : root) {
    const std::string key = item.first.Scalar();
    if (key != "services" && kTopLevelIgnored.count(key) == 0 && key.rfind("x-", 0) != 0) {
      return context.error(item.first, key, "unknown top-level field (services, volumes, networks, secrets, configs, "
                                            "version, x-...)");
    }
  }
  const YAML::Node services = root["services"];
  if (!services || !services.IsMap() || services.size() == 0) {
    return context.error(services ? services : root, "services", "expected a map of at least one service");
  }
  ComposeProject project;
  project.file = where;
  for (const auto& item : services) {
    const std::string name = item.first.Scalar();
    if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") !=
                            std::string::npos) {
      return context.error(item.first, "services", "'" + name + "' is not a service name (letters, digits, . _ -)");
    }
    auto spec = read_service(context, variables, directory, name, item.second, item.first);
    if (!spec) return spec.error();
    project.services.push_back(std::move(*spec));
  }
  if (Status ok = check_dependencies(project, context, services); !ok) return ok.error();
  project.warnings = context.warnings();
  std::sort(project.warnings.begin(), project.warnings.end());
  project.warnings.erase(std::unique(project.warnings.begin(), project.warnings.end()), project.warnings.end());
  return project;
}

Expected<ComposeProject> load_compose(const std::filesystem::path& file, const Variables& variables) {
  std::ifstream in(file);
  if (!in) return make_error(ErrorCode::kNotFound, file.string() + ": cannot read the compose file (no such file?)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::filesystem::path directory = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  return parse_compose(buffer.str(), file.string(), directory, variables);
}

const char* to_string(RestartMode mode) {
  switch (mode) {
    case RestartMode::kNo: return "no";
    case RestartMode::kOnFailure: return "on-failure";
    case RestartMode::kAlways: return "always";
    case RestartMode::kUnlessStopped: return "unless-stopped";
  }
  return "?";
}

const char* to_string(DependCondition condition) {
  switch (condition) {
    case DependCondition::kStarted: return "service_started";
    case DependCondition::kHealthy: return "service_healthy";
    case DependCondition::kCompletedSuccessfully: return "service_completed_successfully";
  }
  return "?";
}

}  // namespace comuros::launch
