#pragma once
// The registry of node types. Registration is an explicit list per operator group
// (`register_io_operators(Registry&)`), never static initialisers a linker can drop (STYLE §4).

#include <concepts>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/node.hpp"
#include "engine/spec.hpp"

namespace fovea {

class Registry {
 public:
  template <class N>
  void add() {
    static_assert(std::derived_from<N, Node>, "a node type must derive from fovea::Node");
    static_assert(requires { { N::spec() } -> std::convertible_to<NodeSpec>; },
                  "a node type needs `static NodeSpec spec()` declaring its ports, parameters and events");
    static_assert(std::is_default_constructible_v<N>,
                  "a node type needs a default constructor; read parameters in configure()");
    add(NodeSpec(N::spec()), [] { return std::unique_ptr<Node>(new N()); });
  }
  void add(NodeSpec spec, std::function<std::unique_ptr<Node>()> factory);

  const NodeSpec* find(std::string_view type) const;
  std::unique_ptr<Node> create(std::string_view type) const;  // throws std::out_of_range
  std::vector<const NodeSpec*> specs() const;                 // sorted by type name
  std::vector<std::string> type_names() const;

  json to_json() const;  // `fovea ops --json`
  json schema() const;   // `fovea schema`: JSON Schema of graph files

 private:
  struct Entry {
    NodeSpec spec;
    std::function<std::unique_ptr<Node>()> factory;
  };
  std::map<std::string, Entry, std::less<>> entries_;
};

// Entry point an out-of-tree operator library exports (`fovea run --plugin lib.so`).
using PluginRegisterFn = void (*)(Registry&);
inline constexpr const char* kPluginSymbol = "fovea_register_operators";
// Loads a shared library and calls its registration function; throws std::runtime_error.
void load_plugin(Registry& registry, const std::string& path);

}  // namespace fovea
