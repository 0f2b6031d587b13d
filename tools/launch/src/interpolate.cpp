#include "comuros/launch/interpolate.h"

#include <cctype>

namespace comuros::launch {

namespace {

bool name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

Error syntax_error(std::string_view text, const std::string& what) {
  return make_error(ErrorCode::kInvalidArgument,
                    "invalid interpolation in '" + std::string(text) + "': " + what + " (write $$ for a literal $)");
}

// Resolves the inside of ${...}: NAME, NAME:-x, NAME-x, NAME:?x, NAME?x.
Expected<std::string> braced(std::string_view whole, std::string_view inside, const VariableLookup& lookup,
                             std::vector<std::string>& warnings) {
  size_t end = 0;
  if (inside.empty() || !name_start(inside[0])) return syntax_error(whole, "'${" + std::string(inside) + "}' needs a variable name");
  while (end < inside.size() && name_char(inside[end])) ++end;
  const std::string name(inside.substr(0, end));
  const std::optional<std::string> value = lookup(name);
  const std::string_view rest = inside.substr(end);
  if (rest.empty()) {
    if (!value) warnings.push_back("variable " + name + " is not set; using an empty string");
    return value.value_or("");
  }
  const bool colon = rest[0] == ':';
  const std::string_view op = rest.substr(colon ? 1 : 0);
  if (op.empty() || (op[0] != '-' && op[0] != '?')) {
    return syntax_error(whole, "'${" + std::string(inside) + "}': use ${NAME}, ${NAME:-default}, ${NAME-default}, " +
                                   "${NAME:?message} or ${NAME?message}");
  }
  const std::string argument(op.substr(1));
  // With a colon, an empty value counts as unset (shell semantics).
  const bool missing = !value || (colon && value->empty());
  if (op[0] == '-') return missing ? argument : *value;
  if (missing) {
    return make_error(ErrorCode::kInvalidArgument,
                      "required variable " + name + " is " + (value ? "empty" : "not set") +
                          (argument.empty() ? std::string() : ": " + argument) + " (set it in the environment, in .env "
                          "beside the compose file, or with --env " + name + "=VALUE)");
  }
  return *value;
}

}  // namespace

Expected<std::string> interpolate(std::string_view text, const VariableLookup& lookup, std::vector<std::string>& warnings) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '$') {
      out += text[i];
      continue;
    }
    if (i + 1 >= text.size()) return syntax_error(text, "'$' at the end");
    const char next = text[i + 1];
    if (next == '$') {
      out += '$';
      ++i;
    } else if (next == '{') {
      const size_t close = text.find('}', i + 2);
      if (close == std::string_view::npos) return syntax_error(text, "'${' without a closing '}'");
      auto value = braced(text, text.substr(i + 2, close - i - 2), lookup, warnings);
      if (!value) return value.error();
      out += *value;
      i = close;
    } else if (name_start(next)) {
      size_t end = i + 1;
      while (end < text.size() && name_char(text[end])) ++end;
      const std::string name(text.substr(i + 1, end - i - 1));
      const auto value = lookup(name);
      if (!value) warnings.push_back("variable " + name + " is not set; using an empty string");
      out += value.value_or("");
      i = end - 1;
    } else {
      return syntax_error(text, std::string("'$") + next + "' is not a variable reference");
    }
  }
  return out;
}

}  // namespace comuros::launch
