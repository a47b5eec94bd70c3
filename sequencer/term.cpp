#include "sequencer/term.hpp"

#include <cstdio>

namespace fovea::seq {

SExpr symbol(std::string name) {
  SExpr s;
  s.kind = SExpr::Kind::symbol;
  s.text = std::move(name);
  return s;
}

SExpr number(double value) {
  SExpr s;
  const auto as_int = static_cast<int64_t>(value);
  if (static_cast<double>(as_int) == value && value > -1e15 && value < 1e15) {
    s.kind = SExpr::Kind::integer;
    s.integer = as_int;
    s.text = std::to_string(as_int);
  } else {
    s.kind = SExpr::Kind::real;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", value);
    s.text = buf;
  }
  s.real = value;
  return s;
}

SExpr list(std::vector<SExpr> items) {
  SExpr s;
  s.kind = SExpr::Kind::list;
  s.items = std::move(items);
  return s;
}

bool same_term(const SExpr& a, const SExpr& b) {
  if (a.is_number() && b.is_number()) return a.real == b.real;
  if (a.kind != b.kind) return false;
  if (a.kind != SExpr::Kind::list) return a.text == b.text;
  if (a.items.size() != b.items.size()) return false;
  for (size_t i = 0; i < a.items.size(); ++i)
    if (!same_term(a.items[i], b.items[i])) return false;
  return true;
}

bool term_less(const SExpr& a, const SExpr& b) { return a.str() < b.str(); }

bool unify(const SExpr& pattern, const SExpr& value, Bindings& b) {
  if (pattern.is_variable()) {
    if (pattern.text == "?_") return true;
    auto [it, fresh] = b.emplace(pattern.text, value);
    return fresh || same_term(it->second, value);
  }
  if (pattern.kind == SExpr::Kind::list) {
    if (!value.is_list() || value.items.size() != pattern.items.size()) return false;
    for (size_t i = 0; i < pattern.items.size(); ++i)
      if (!unify(pattern.items[i], value.items[i], b)) return false;
    return true;
  }
  return same_term(pattern, value);
}

SExpr substitute(const SExpr& pattern, const Bindings& b) {
  if (pattern.is_variable()) {
    auto it = b.find(pattern.text);
    return it == b.end() ? pattern : it->second;
  }
  if (pattern.kind != SExpr::Kind::list) return pattern;
  SExpr out = pattern;
  for (SExpr& item : out.items) item = substitute(item, b);
  return out;
}

std::optional<std::string> unbound_variable(const SExpr& term, const Bindings& b) {
  if (term.is_variable()) {
    if (term.text == "?_" || b.count(term.text)) return std::nullopt;
    return term.text;
  }
  for (const SExpr& item : term.items)
    if (auto v = unbound_variable(item, b)) return v;
  return std::nullopt;
}

std::optional<SExpr> term_from_json(const json& value) {
  if (value.is_string()) return symbol(value.get<std::string>());
  if (value.is_boolean()) return symbol(value.get<bool>() ? "true" : "false");
  if (value.is_number()) return number(value.get<double>());
  if (value.is_array()) {
    std::vector<SExpr> items;
    for (const json& v : value) {
      auto t = term_from_json(v);
      if (!t) return std::nullopt;
      items.push_back(std::move(*t));
    }
    return list(std::move(items));
  }
  return std::nullopt;
}

json term_to_json(const SExpr& term) {
  switch (term.kind) {
    case SExpr::Kind::integer: return term.integer;
    case SExpr::Kind::real: return term.real;
    case SExpr::Kind::symbol:
    case SExpr::Kind::string: return term.text;
    case SExpr::Kind::list: {
      json out = json::array();
      for (const SExpr& item : term.items) out.push_back(term_to_json(item));
      return out;
    }
  }
  return nullptr;
}

}  // namespace fovea::seq
