#include "engine/registry.hpp"

#include <dlfcn.h>

#include <stdexcept>

namespace fovea {

void Registry::add(NodeSpec spec, std::function<std::unique_ptr<Node>()> factory) {
  if (spec.type.empty()) throw std::logic_error("node spec without a type name");
  for (const auto& p : spec.inputs)
    if (!find_port_type(p.type)) throw std::logic_error(spec.type + ": input '" + p.name + "' has unknown type " + p.type);
  for (const auto& p : spec.outputs)
    if (!find_port_type(p.type)) throw std::logic_error(spec.type + ": output '" + p.name + "' has unknown type " + p.type);
  std::string name = spec.type;
  if (!entries_.emplace(name, Entry{std::move(spec), std::move(factory)}).second)
    throw std::logic_error("node type '" + name + "' registered twice");
}

const NodeSpec* Registry::find(std::string_view type) const {
  auto it = entries_.find(type);
  return it == entries_.end() ? nullptr : &it->second.spec;
}

std::unique_ptr<Node> Registry::create(std::string_view type) const {
  auto it = entries_.find(type);
  if (it == entries_.end()) throw std::out_of_range("unknown node type '" + std::string(type) + "'");
  return it->second.factory();
}

std::vector<const NodeSpec*> Registry::specs() const {
  std::vector<const NodeSpec*> out;
  for (const auto& [name, e] : entries_) out.push_back(&e.spec);
  return out;
}

std::vector<std::string> Registry::type_names() const {
  std::vector<std::string> out;
  for (const auto& [name, e] : entries_) out.push_back(name);
  return out;
}

json Registry::to_json() const {
  json types = json::array();
  for (const auto* s : specs()) types.push_back(s->to_json());
  json port_types = json::array();
  for (const auto* t : all_port_types()) port_types.push_back({{"name", t->name}, {"doc", t->doc}});
  return {{"fovea", 1}, {"port_types", port_types}, {"types", types}};
}

void load_plugin(Registry& registry, const std::string& path) {
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw std::runtime_error("cannot load plugin " + path + ": " + dlerror());
  auto* fn = reinterpret_cast<PluginRegisterFn>(dlsym(handle, kPluginSymbol));  // NOLINT
  if (!fn)
    throw std::runtime_error("plugin " + path + " does not export `extern \"C\" void " + kPluginSymbol +
                             "(fovea::Registry&)`");
  fn(registry);  // the library stays loaded for the life of the process: its nodes live in graphs
}

}  // namespace fovea
