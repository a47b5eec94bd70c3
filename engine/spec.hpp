#pragma once
// The node contract's one declaration (DESIGN §3, STYLE §1): ports, parameters and events of a
// node type. The same NodeSpec drives the runtime, graph validation, `fovea ops`, the JSON Schema
// of graph files and the test harness.

#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/diagnostic.hpp"
#include "engine/packet.hpp"
#include "engine/types.hpp"

namespace fovea {

enum class InputMode { trigger, latest };
enum class SourceKind { none, file, live };  // file sources never drop; live sources drop oldest
enum class ParamType { boolean, integer, number, string, path, string_list, any_json };

const char* to_string(InputMode m);
const char* to_string(SourceKind k);
const char* to_string(ParamType t);

struct PortSpec {
  std::string name;
  std::string type;  // a PortType name
  InputMode mode = InputMode::trigger;
  std::string doc;
  // An optional input may stay unconnected; the node still runs in a wave where it is empty (it
  // reads nullptr). A node runs in a wave when every required trigger input holds a packet and at
  // least one trigger input does. Sinks declare all their inputs optional.
  bool optional = false;
  // Inputs only: a command deadline (s, 0 = none). When no fresh packet arrives on this input for
  // that long while the node is active, the runtime calls Node::safe_action and emits
  // `command.timeout` (DESIGN §6, actuator safety). `safe_action` names what the node then does
  // ("hold", "stop") for docs and describe.
  double deadline = 0;
  std::string safe_action{};  // (a default initializer: brace-initialised PortSpecs may omit it)
};

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::string;
  json default_value;                // null: required
  std::optional<double> min, max;    // numbers and integers
  std::vector<std::string> choices;  // strings: enum
  std::string doc;
  bool dynamic = false;  // may change while the node is active
  bool required() const { return default_value.is_null(); }
};

struct EventSpec {
  std::string name;
  std::vector<std::string> fields;
  std::string doc;
};

struct NodeSpec {
  std::string type;
  std::string doc;
  SourceKind source = SourceKind::none;
  std::vector<PortSpec> inputs, outputs;
  std::vector<ParamSpec> params;
  std::vector<EventSpec> events;
  // Exclusive resources the node claims (a device, the PTU): two nodes of one graph may not claim
  // the same one. `${name}` expands to the value of parameter `name`, e.g. "serial:${device}".
  std::vector<std::string> resources;
  // May stand in a graph with no input connected: it also acts between waves, on parameter
  // updates (hw.speech in the robot's base: it waits for `say`, and hears its `heard` parameter).
  bool standby = false;
  // Checks what the parameters name, beyond their types: a model file's contents, the names
  // defined in it. validate_graph runs it on the completed parameters (paths resolved), so
  // `fovea validate` and a control-socket edit report a malformed colour table or model base with
  // its JSON pointer before any node is built. A problem in the file carries that file; one in
  // the parameters carries no file and a pointer under the node ("/params/colors/0"). configure()
  // still checks the same when it loads the file.
  using ParamCheck = std::function<Diagnostics(const json& params, const std::filesystem::path& graph_dir)>;
  ParamCheck check;
  bool has_deadlines() const;

  const PortSpec* input(std::string_view name) const;
  const PortSpec* output(std::string_view name) const;
  const ParamSpec* param(std::string_view name) const;
  int input_index(std::string_view name) const;  // -1 when absent
  int output_index(std::string_view name) const;
  json to_json() const;
};

// Typed port handles: a node declares them as constants and uses them in process(), so a port is
// never looked up by string on the hot path. The index is the port's position in the spec.
template <class T>
struct In {
  int index;
};
template <class T>
struct Out {
  int index;
};

// Builds a NodeSpec; checks that handles are declared in index order, so the handle a node uses
// in process() is the port the graph file names.
class SpecBuilder {
 public:
  explicit SpecBuilder(std::string type, std::string doc = {});

  template <class T>
  SpecBuilder& input(In<T> h, std::string name, InputMode mode, std::string doc, bool optional = false) {
    check_index(h.index, spec_.inputs.size(), name);
    spec_.inputs.push_back({std::move(name), PortTraits<T>::type().name, mode, std::move(doc), optional, 0, {}});
    return *this;
  }
  template <class T>
  SpecBuilder& output(Out<T> h, std::string name, std::string doc) {
    check_index(h.index, spec_.outputs.size(), name);
    spec_.outputs.push_back(
        {std::move(name), PortTraits<T>::type().name, InputMode::trigger, std::move(doc), false, 0, {}});
    return *this;
  }
  SpecBuilder& source(SourceKind k) {
    spec_.source = k;
    return *this;
  }
  SpecBuilder& standby() {
    spec_.standby = true;
    return *this;
  }
  // The input declared last gets a command deadline and names its safe action.
  SpecBuilder& deadline(double seconds, std::string safe_action);
  SpecBuilder& resource(std::string name);
  SpecBuilder& param(ParamSpec p);
  // Shorthands for the common parameter kinds.
  SpecBuilder& flag(std::string name, bool def, std::string doc, bool dynamic = false);
  SpecBuilder& integer(std::string name, json def, std::optional<double> min, std::optional<double> max,
                       std::string doc, bool dynamic = false);
  SpecBuilder& number(std::string name, json def, std::optional<double> min, std::optional<double> max, std::string doc,
                      bool dynamic = false);
  SpecBuilder& text(std::string name, json def, std::string doc, bool dynamic = false);
  SpecBuilder& choice(std::string name, std::string def, std::vector<std::string> choices, std::string doc,
                      bool dynamic = false);
  SpecBuilder& path(std::string name, json def, std::string doc);
  SpecBuilder& check(NodeSpec::ParamCheck c) {
    spec_.check = std::move(c);
    return *this;
  }
  SpecBuilder& event(std::string name, std::vector<std::string> fields, std::string doc);

  NodeSpec build() const { return spec_; }
  operator NodeSpec() const { return spec_; }  // NOLINT(google-explicit-constructor)

 private:
  void check_index(int index, size_t expected, const std::string& name) const;
  NodeSpec spec_;
};

}  // namespace fovea
