#include "engine/params.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fovea {

std::string format(const Diagnostic& d) {
  std::ostringstream o;
  if (!d.file.empty()) o << d.file;
  if (d.line > 0) o << ':' << d.line << ':' << d.column;
  if (!d.file.empty() || d.line > 0) o << ": ";
  if (!d.pointer.empty()) o << d.pointer << ": ";
  o << d.message;
  return o.str();
}

std::string pointer_escape(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

namespace {
std::string type_word(const json& v) {
  if (v.is_boolean()) return "a boolean";
  if (v.is_number_integer() || v.is_number_unsigned()) return "an integer";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}
std::string num(double x) {
  std::ostringstream o;
  o << x;
  return o.str();
}
}  // namespace

std::string check_param_value(const ParamSpec& p, const json& v) {
  auto expected = [&](const char* what) { return std::string("expected ") + what + ", got " + type_word(v) + " " + v.dump(); };
  switch (p.type) {
    case ParamType::boolean:
      if (!v.is_boolean()) return expected("a boolean");
      break;
    case ParamType::integer:
      if (!(v.is_number_integer() || v.is_number_unsigned())) return expected("an integer");
      break;
    case ParamType::number:
      if (!v.is_number()) return expected("a number");
      if (!std::isfinite(v.get<double>())) return "expected a finite number";
      break;
    case ParamType::string:
    case ParamType::path:
      if (!v.is_string()) return expected("a string");
      break;
    case ParamType::string_list:
      if (!v.is_array()) return expected("an array of strings");
      for (const auto& e : v)
        if (!e.is_string()) return "expected an array of strings, found " + type_word(e) + " " + e.dump();
      break;
    case ParamType::any_json: break;
  }
  if (v.is_number()) {
    double x = v.get<double>();
    if ((p.min && x < *p.min) || (p.max && x > *p.max)) {
      std::string range = "[" + (p.min ? num(*p.min) : std::string("-inf")) + ", " +
                          (p.max ? num(*p.max) : std::string("inf")) + "]";
      return v.dump() + " is out of range " + range;
    }
  }
  if (!p.choices.empty() && v.is_string()) {
    bool ok = false;
    for (const auto& c : p.choices) ok = ok || c == v.get<std::string>();
    if (!ok) {
      std::string list;
      for (size_t i = 0; i < p.choices.size(); ++i) list += (i ? ", " : "") + p.choices[i];
      return v.dump() + " is not one of " + list;
    }
  }
  return {};
}

std::string resolve_path(const std::string& value, const std::filesystem::path& base_dir) {
  if (value.empty() || value == "-") return value;
  std::filesystem::path p(value);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (base_dir / p).lexically_normal().string();
}

namespace {
std::string join_names(const std::vector<ParamSpec>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i].name;
  return s;
}

// Levenshtein distance, for "did you mean" hints.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

std::string did_you_mean(const std::string& word, const std::vector<std::string>& known) {
  std::string best;
  size_t best_d = std::max<size_t>(3, word.size() / 3) + 1;
  for (const auto& k : known)
    if (size_t d = edit_distance(word, k); d < best_d) best_d = d, best = k;
  return best.empty() ? "" : " (did you mean \"" + best + "\"?)";
}

json complete_params(const NodeSpec& spec, const json& given, const ParamOriginFn& origin_of,
                     const std::string& node_file, const std::string& node_pointer, Diagnostics& errors) {
  json out = json::object();
  if (!given.is_null() && !given.is_object()) {
    errors.push_back({node_file, node_pointer + "/params", "\"params\" must be an object"});
    return out;
  }
  if (given.is_object()) {
    for (const auto& [key, value] : given.items()) {
      ParamOrigin where = origin_of(key);
      const ParamSpec* p = spec.param(key);
      if (!p) {
        std::vector<std::string> known;
        for (const auto& sp : spec.params) known.push_back(sp.name);
        errors.push_back({where.file, where.pointer,
                          "unknown parameter \"" + key + "\" of " + spec.type + did_you_mean(key, known) +
                              (known.empty() ? " (it has none)" : " (known: " + join_names(spec.params) + ")")});
        continue;
      }
      if (auto why = check_param_value(*p, value); !why.empty()) {
        errors.push_back({where.file, where.pointer, why});
        continue;
      }
      out[key] = p->type == ParamType::path ? json(resolve_path(value.get<std::string>(), where.base_dir)) : value;
    }
  }
  for (const auto& p : spec.params) {
    if (given.is_object() && given.contains(p.name)) continue;
    if (p.required())
      errors.push_back({node_file, node_pointer,
                        "missing required parameter \"" + p.name + "\" of " + spec.type + ": " + p.doc});
    else
      out[p.name] = p.default_value;
  }
  return out;
}

json complete_params(const NodeSpec& spec, const json& given, const std::filesystem::path& base_dir,
                     const std::string& file, const std::string& pointer, Diagnostics& errors) {
  auto origin = [&](const std::string& key) { return ParamOrigin{file, pointer + "/" + pointer_escape(key), base_dir}; };
  return complete_params(spec, given, origin, file, pointer, errors);
}

}  // namespace fovea
