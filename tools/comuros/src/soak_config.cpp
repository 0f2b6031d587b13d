#include "soak_config.h"

#include <fstream>

#include <nlohmann/json.hpp>

namespace comuros::cli {

using nlohmann::json;

namespace {

Error bad(const std::filesystem::path& file, const std::string& what) {
  return make_error(ErrorCode::kInvalidArgument, file.string() + ": " + what);
}

// A positive number field, or the default when absent.
Expected<double> seconds_field(const json& doc, const char* name, double fallback, const std::filesystem::path& file,
                               bool zero_ok = false) {
  if (!doc.contains(name)) return fallback;
  if (!doc[name].is_number()) return bad(file, std::string("'") + name + "' must be a number of seconds");
  const double value = doc[name].get<double>();
  if (value < 0.0 || (!zero_ok && value == 0.0)) {
    return bad(file, std::string("'") + name + "' must be " + (zero_ok ? "0 or more" : "more than 0"));
  }
  return value;
}

}  // namespace

Expected<SoakConfig> load_soak_config(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    return make_error(ErrorCode::kNotFound, "cannot read soak file " + file.string() +
                                                " (give one with --config FILE, or add soak.json to the scenario's directory)");
  }
  const json doc = json::parse(in, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return bad(file, "not a JSON object");
  SoakConfig config;
  config.file = file;
  struct Field {
    const char* name;
    double* target;
    bool zero_ok;
  };
  double minutes = config.duration_s / 60.0;
  for (const Field& field : {Field{"minutes", &minutes, false}, Field{"warmup_s", &config.warmup_s, true},
                             Field{"sample_every_s", &config.sample_every_s, false},
                             Field{"table_every_s", &config.table_every_s, false},
                             Field{"disrupt_every_s", &config.disrupt_every_s, true},
                             Field{"first_disruption_s", &config.first_disruption_s, true},
                             Field{"round_timeout_s", &config.round_timeout_s, false},
                             Field{"round_pause_s", &config.round_pause_s, true},
                             Field{"command_resend_s", &config.command_resend_s, false},
                             Field{"watchdog_s", &config.watchdog_s, false},
                             Field{"growth_target_pct", &config.growth_target_pct, true},
                             Field{"growth_min_window_s", &config.growth_min_window_s, true}}) {
    auto value = seconds_field(doc, field.name, *field.target, file, field.zero_ok);
    if (!value) return value.error();
    *field.target = *value;
  }
  config.duration_s = minutes * 60.0;
  if (doc.contains("seed")) {
    if (!doc["seed"].is_number_unsigned()) return bad(file, "'seed' must be a whole number (0 = random)");
    config.seed = doc["seed"].get<unsigned long long>();
  }
  if (!doc.contains("rounds") || !doc["rounds"].is_array() || doc["rounds"].empty()) {
    return bad(file, "'rounds' must be a non-empty list of rounds, each a list of commands, e.g. "
                     "[[\"waffle go to the bottle\"], [\"waffle go to (0.6, 1.2)\"]]");
  }
  for (const json& round : doc["rounds"]) {
    if (!round.is_array() || round.empty()) return bad(file, "each entry of 'rounds' must be a non-empty list of commands");
    std::vector<std::string> commands;
    for (const json& command : round) {
      if (!command.is_string() || command.get<std::string>().empty()) return bad(file, "a command of 'rounds' is not a text");
      commands.push_back(command.get<std::string>());
    }
    config.rounds.push_back(std::move(commands));
  }
  if (doc.contains("faults")) {
    if (!doc["faults"].is_array()) return bad(file, "'faults' must be a list");
    for (const json& entry : doc["faults"]) {
      SoakFault fault;
      fault.kind = entry.value("kind", "");
      if (fault.kind == "kill" || fault.kind == "freeze") {
        fault.process = entry.value("process", "");
        if (fault.process.empty()) return bad(file, "a '" + fault.kind + "' fault needs 'process' (a service name such as task-manager or driver-sim/*)");
        auto restart = seconds_field(entry, "restart_after_s", fault.restart_after_s, file, true);
        if (!restart) return restart.error();
        fault.restart_after_s = *restart;
        fault.restart_after_chat = entry.value("restart_after_chat", "");
        auto chat_timeout = seconds_field(entry, "restart_after_chat_timeout_s", fault.restart_after_chat_timeout_s, file);
        if (!chat_timeout) return chat_timeout.error();
        fault.restart_after_chat_timeout_s = *chat_timeout;
      } else if (fault.kind == "event") {
        fault.source = entry.value("source", "soak");
        fault.text = entry.value("text", "");
        if (fault.text.empty()) return bad(file, "an 'event' fault needs 'text'");
      } else {
        return bad(file, "fault kind '" + fault.kind + "' is unknown (kill, freeze or event)");
      }
      config.faults.push_back(std::move(fault));
    }
  }
  return config;
}

}  // namespace comuros::cli
