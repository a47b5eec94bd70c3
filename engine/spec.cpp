#include "engine/spec.hpp"

namespace fovea {

const char* to_string(InputMode m) { return m == InputMode::trigger ? "trigger" : "latest"; }
const char* to_string(SourceKind k) {
  switch (k) {
    case SourceKind::none: return "none";
    case SourceKind::file: return "file";
    case SourceKind::live: return "live";
  }
  return "none";
}
const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::boolean: return "bool";
    case ParamType::integer: return "int";
    case ParamType::number: return "number";
    case ParamType::string: return "string";
    case ParamType::path: return "path";
    case ParamType::string_list: return "string_list";
    case ParamType::any_json: return "json";
  }
  return "json";
}

namespace {
template <class V>
auto find_named(const V& v, std::string_view name) -> decltype(&v.front()) {
  for (const auto& x : v)
    if (x.name == name) return &x;
  return nullptr;
}
template <class V>
int index_named(const V& v, std::string_view name) {
  for (size_t i = 0; i < v.size(); ++i)
    if (v[i].name == name) return static_cast<int>(i);
  return -1;
}
}  // namespace

const PortSpec* NodeSpec::input(std::string_view name) const { return find_named(inputs, name); }
const PortSpec* NodeSpec::output(std::string_view name) const { return find_named(outputs, name); }
const ParamSpec* NodeSpec::param(std::string_view name) const { return find_named(params, name); }
int NodeSpec::input_index(std::string_view name) const { return index_named(inputs, name); }
int NodeSpec::output_index(std::string_view name) const { return index_named(outputs, name); }

json NodeSpec::to_json() const {
  json j;
  j["type"] = type;
  j["doc"] = doc;
  j["source"] = fovea::to_string(source);
  if (standby) j["standby"] = true;  // may run with no input connected
  auto ports = [](const std::vector<PortSpec>& v, bool in) {
    json a = json::array();
    for (const auto& p : v) {
      json e = {{"name", p.name}, {"type", p.type}, {"doc", p.doc}};
      if (in) {
        e["mode"] = fovea::to_string(p.mode);
        e["optional"] = p.optional;
        if (p.deadline > 0) {
          e["deadline"] = p.deadline;
          e["safe_action"] = p.safe_action;
        }
      }
      a.push_back(e);
    }
    return a;
  };
  j["inputs"] = ports(inputs, true);
  j["outputs"] = ports(outputs, false);
  j["params"] = json::array();
  for (const auto& p : params) {
    json e = {{"name", p.name},       {"type", fovea::to_string(p.type)}, {"default", p.default_value}, {"doc", p.doc},
              {"dynamic", p.dynamic}, {"required", p.required()}};
    if (p.min) e["min"] = *p.min;
    if (p.max) e["max"] = *p.max;
    if (!p.choices.empty()) e["choices"] = p.choices;
    j["params"].push_back(e);
  }
  j["events"] = json::array();
  for (const auto& e : events) j["events"].push_back({{"name", e.name}, {"fields", e.fields}, {"doc", e.doc}});
  if (!resources.empty()) j["resources"] = resources;
  return j;
}

SpecBuilder::SpecBuilder(std::string type, std::string doc) {
  spec_.type = std::move(type);
  spec_.doc = std::move(doc);
}

void SpecBuilder::check_index(int index, size_t expected, const std::string& name) const {
  if (index < 0 || static_cast<size_t>(index) != expected)
    throw std::logic_error(spec_.type + ": port '" + name + "' has handle index " + std::to_string(index) +
                           " but is declared at position " + std::to_string(expected) +
                           "; declare ports in the order of their handle indexes");
}

bool NodeSpec::has_deadlines() const {
  for (const auto& p : inputs)
    if (p.deadline > 0) return true;
  return false;
}

SpecBuilder& SpecBuilder::deadline(double seconds, std::string safe_action) {
  if (spec_.inputs.empty()) throw std::logic_error(spec_.type + ": deadline() before any input");
  if (!(seconds > 0)) throw std::logic_error(spec_.type + ": a command deadline must be positive");
  spec_.inputs.back().deadline = seconds;
  spec_.inputs.back().safe_action = std::move(safe_action);
  return *this;
}

SpecBuilder& SpecBuilder::resource(std::string name) {
  spec_.resources.push_back(std::move(name));
  return *this;
}

SpecBuilder& SpecBuilder::param(ParamSpec p) {
  if (spec_.param(p.name)) throw std::logic_error(spec_.type + ": parameter '" + p.name + "' declared twice");
  spec_.params.push_back(std::move(p));
  return *this;
}
SpecBuilder& SpecBuilder::flag(std::string name, bool def, std::string doc, bool dynamic) {
  return param({std::move(name), ParamType::boolean, def, {}, {}, {}, std::move(doc), dynamic});
}
SpecBuilder& SpecBuilder::integer(std::string name, json def, std::optional<double> min, std::optional<double> max,
                                  std::string doc, bool dynamic) {
  return param({std::move(name), ParamType::integer, std::move(def), min, max, {}, std::move(doc), dynamic});
}
SpecBuilder& SpecBuilder::number(std::string name, json def, std::optional<double> min, std::optional<double> max,
                                 std::string doc, bool dynamic) {
  return param({std::move(name), ParamType::number, std::move(def), min, max, {}, std::move(doc), dynamic});
}
SpecBuilder& SpecBuilder::text(std::string name, json def, std::string doc, bool dynamic) {
  return param({std::move(name), ParamType::string, std::move(def), {}, {}, {}, std::move(doc), dynamic});
}
SpecBuilder& SpecBuilder::choice(std::string name, std::string def, std::vector<std::string> choices, std::string doc,
                                 bool dynamic) {
  return param(
      {std::move(name), ParamType::string, std::move(def), {}, {}, std::move(choices), std::move(doc), dynamic});
}
SpecBuilder& SpecBuilder::path(std::string name, json def, std::string doc) {
  return param({std::move(name), ParamType::path, std::move(def), {}, {}, {}, std::move(doc), false});
}
SpecBuilder& SpecBuilder::event(std::string name, std::vector<std::string> fields, std::string doc) {
  spec_.events.push_back({std::move(name), std::move(fields), std::move(doc)});
  return *this;
}

}  // namespace fovea
