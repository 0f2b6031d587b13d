#include "comuros/planning/domain.h"

#include <cctype>

#include "json_access.h"

namespace comuros::planning {

using detail::at_index;
using detail::at_key;
using detail::invalid;

namespace {

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

bool is_identifier(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

Expected<ArgType> parse_arg_type(const std::string& t, const std::string& where) {
  if (t == "target") return ArgType::kTarget;
  if (t == "object") return ArgType::kObject;
  if (t == "robot") return ArgType::kRobot;
  if (t == "place") return ArgType::kPlace;
  if (t == "number") return ArgType::kNumber;
  if (t == "string") return ArgType::kString;
  return invalid(where, "unknown argument type '" + t + "' (use target, object, robot, place, number, string)");
}

}  // namespace

bool PrimitiveSchema::is_motion() const {
  if (add.empty()) return false;
  for (const auto& p : add)
    if (p.pred != "at" || p.terms.empty() || p.terms[0].kind != Term::Kind::kSelf) return false;
  return true;
}

Expected<Pattern> parse_pattern(std::string_view text, const std::vector<ArgDecl>& args, bool allow_wildcard,
                                const std::string& where) {
  std::string s = trim(text);
  auto open = s.find('(');
  if (open == std::string::npos || s.back() != ')')
    return invalid(where, "cannot parse fact '" + s + "' (expected pred(term, ...))");
  Pattern p;
  p.pred = trim(std::string_view(s).substr(0, open));
  if (!is_identifier(p.pred)) return invalid(where, "bad predicate name in '" + s + "'");
  std::string inner = s.substr(open + 1, s.size() - open - 2);
  if (trim(inner).empty()) return p;
  std::size_t start = 0;
  while (start <= inner.size()) {
    auto comma = inner.find(',', start);
    std::string term = trim(std::string_view(inner).substr(start, comma == std::string::npos ? std::string::npos
                                                                                               : comma - start));
    Term t;
    if (term == "self") {
      t.kind = Term::Kind::kSelf;
    } else if (term == "?") {
      if (!allow_wildcard) return invalid(where, "'?' is only allowed in del: '" + s + "'");
      t.kind = Term::Kind::kWildcard;
    } else {
      bool found = false;
      for (std::size_t i = 0; i < args.size(); ++i)
        if (args[i].name == term) {
          t.kind = Term::Kind::kArg;
          t.arg = i;
          found = true;
        }
      if (!found)
        return invalid(where, "'" + term + "' in '" + s + "' is neither self, ? nor an argument of the primitive");
    }
    p.terms.push_back(t);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return p;
}

Expected<PrimitiveSchema> parse_primitive(const nlohmann::json& decl, const std::string& where) {
  PrimitiveSchema prim;
  if (!decl.is_object()) return invalid(where, "must be an object");
  if (auto e = detail::get_string(decl, where, "name", prim.name, true)) return *e;
  if (!is_identifier(prim.name)) return invalid(at_key(where, "name"), "must be an identifier, got '" + prim.name + "'");
  if (auto e = detail::get_string(decl, where, "verb", prim.verb, false)) return *e;
  if (!prim.verb.empty() && prim.verb != "push") return invalid(at_key(where, "verb"), "'" + prim.verb + "': only \"push\" (or omit it)");
  const nlohmann::json* args = nullptr;
  if (auto e = detail::get_array(decl, where, "args", args, false)) return *e;
  if (args != nullptr) {
    for (std::size_t i = 0; i < args->size(); ++i) {
      std::string w = at_index(at_key(where, "args"), i);
      ArgDecl a;
      std::string type = "target";
      if (auto e = detail::get_string((*args)[i], w, "name", a.name, true)) return *e;
      if (auto e = detail::get_string((*args)[i], w, "type", type, true)) return *e;
      auto t = parse_arg_type(type, at_key(w, "type"));
      if (!t) return t.error();
      a.type = *t;
      if (!is_identifier(a.name) || a.name == "self") return invalid(at_key(w, "name"), "bad argument name");
      prim.args.push_back(a);
    }
  }
  for (const char* key : {"pre", "add", "del"}) {
    std::vector<std::string> facts;
    if (auto e = detail::get_string_list(decl, where, key, facts, false)) return *e;
    std::string k = key;
    for (std::size_t i = 0; i < facts.size(); ++i) {
      std::string w = at_index(at_key(where, k), i);
      if (k == "pre") {
        std::vector<Pattern> alternatives;
        std::size_t start = 0;
        while (true) {
          auto bar = facts[i].find('|', start);
          auto part = std::string_view(facts[i]).substr(start, bar == std::string::npos ? std::string::npos
                                                                                       : bar - start);
          auto p = parse_pattern(part, prim.args, false, w);
          if (!p) return p.error();
          alternatives.push_back(std::move(*p));
          if (bar == std::string::npos) break;
          start = bar + 1;
        }
        prim.pre.push_back(std::move(alternatives));
      } else {
        auto p = parse_pattern(facts[i], prim.args, k == "del", w);
        if (!p) return p.error();
        (k == "add" ? prim.add : prim.del).push_back(std::move(*p));
      }
    }
  }
  return prim;
}

Expected<std::vector<PrimitiveSchema>> parse_primitives(const nlohmann::json& list, const std::string& where) {
  if (!list.is_array()) return invalid(where, "must be an array");
  std::vector<PrimitiveSchema> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    auto p = parse_primitive(list[i], at_index(where, i));
    if (!p) return p.error();
    out.push_back(std::move(*p));
  }
  return out;
}

std::optional<Atom> instantiate(const Pattern& p, const std::string& self, const std::vector<std::string>& values) {
  Atom a;
  a.pred = p.pred;
  for (const auto& t : p.terms) {
    switch (t.kind) {
      case Term::Kind::kSelf: a.args.push_back(self); break;
      case Term::Kind::kArg: a.args.push_back(t.arg < values.size() ? values[t.arg] : std::string()); break;
      case Term::Kind::kWildcard: return std::nullopt;
    }
  }
  return a;
}

const std::string& term_value(const Term& t, const std::string& self, const std::vector<std::string>& values) {
  return t.kind == Term::Kind::kArg && t.arg < values.size() ? values[t.arg] : self;
}

bool matches(const Pattern& p, const std::string& self, const std::vector<std::string>& values, const Atom& atom) {
  if (p.pred != atom.pred || p.terms.size() != atom.args.size()) return false;
  for (std::size_t i = 0; i < p.terms.size(); ++i) {
    const auto& t = p.terms[i];
    if (t.kind == Term::Kind::kWildcard) continue;
    if (term_value(t, self, values) != atom.args[i]) return false;
  }
  return true;
}

}  // namespace comuros::planning
