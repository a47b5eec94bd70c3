// JSON Schema (draft 2020-12) of graph files, generated from the registry: the same declaration
// that drives validation (STYLE §1). The schema checks what a schema can: node types, parameter
// names, types, ranges and enums. Graph-level checks (edges, cycles, includes) stay in validate.
#include "engine/registry.hpp"

namespace fovea {

namespace {

const char* kPlaceholderPattern = "^\\$\\{[A-Za-z_][A-Za-z0-9_]*\\}$";

json param_schema(const ParamSpec& p) {
  json s;
  switch (p.type) {
    case ParamType::boolean: s = {{"type", "boolean"}}; break;
    case ParamType::integer: s = {{"type", "integer"}}; break;
    case ParamType::number: s = {{"type", "number"}}; break;
    case ParamType::string:
    case ParamType::path: s = {{"type", "string"}}; break;
    case ParamType::string_list: s = {{"type", "array"}, {"items", {{"type", "string"}}}}; break;
    case ParamType::any_json: s = json::object(); break;
  }
  if (p.min) s["minimum"] = *p.min;
  if (p.max) s["maximum"] = *p.max;
  if (!p.choices.empty()) s["enum"] = p.choices;
  s["description"] = p.doc;
  // A behaviour file may hold a whole-string placeholder instead of the value (DESIGN §4).
  return {{"anyOf", json::array({s, {{"type", "string"}, {"pattern", kPlaceholderPattern}}})}};
}

}  // namespace

json Registry::schema() const {
  json node_types = json::array();
  json rules = json::array();
  for (const auto* spec : specs()) {
    node_types.push_back(spec->type);
    json props = json::object();
    for (const auto& p : spec->params) props[p.name] = param_schema(p);
    rules.push_back({{"if", {{"properties", {{"type", {{"const", spec->type}}}}}, {"required", {"type"}}}},
                     {"then",
                      {{"properties",
                        {{"params", {{"type", "object"}, {"properties", props}, {"additionalProperties", false}}}}}}}});
  }
  json node = {{"type", "object"},
               {"properties",
                {{"type", {{"enum", node_types}, {"description", "node type, see `fovea ops`"}}},
                 {"params", {{"type", "object"}}},
                 {"doc", {{"type", "string"}}}}},
               {"additionalProperties", false},
               {"allOf", rules}};
  json edge = {{"type", "array"},
               {"prefixItems", {{{"type", "string"}, {"pattern", "^[^.]+\\.[^.]+$"}},
                                {{"type", "string"}, {"pattern", "^[^.]+\\.[^.]+$"}}}},
               {"minItems", 2},
               {"maxItems", 2}};
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"$id", "https://fovea.invalid/schema/graph-1.json"},
          {"title", "Fovea graph file, format 1"},
          {"type", "object"},
          {"required", {"fovea"}},
          {"properties",
           {{"fovea", {{"const", 1}, {"description", "graph format version"}}},
            {"name", {{"type", "string"}}},
            {"doc", {{"type", "string"}}},
            {"args", {{"type", "object"}, {"description", "defaults of ${name} placeholders"}}},
            {"include", {{"type", "array"}, {"items", {{"type", "string"}}}}},
            {"remove", {{"type", "array"}, {"items", {{"type", "string"}}}}},
            {"nodes",
             {{"type", "object"},
              {"propertyNames", {{"pattern", "^[^.]+$"}, {"description", "node ids: non-empty, no '.'"}}},
              {"additionalProperties", {{"$ref", "#/$defs/node"}}}}},
            {"edges", {{"type", "array"}, {"items", {{"$ref", "#/$defs/edge"}}}}}}},
          {"additionalProperties", false},
          {"$defs", {{"node", node}, {"edge", edge}}}};
}

}  // namespace fovea
