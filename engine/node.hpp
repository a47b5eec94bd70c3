#pragma once
// The node contract (DESIGN §3): a node type is a class with `static NodeSpec spec()`, a default
// constructor, and process(ctx). Lifecycle: created → configured → active → inactive → finalized,
// plus error; the runtime (or the test harness) drives it.

#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/clock.hpp"
#include "engine/events.hpp"
#include "engine/packet.hpp"
#include "engine/spec.hpp"
#include "engine/types.hpp"

namespace fovea {

enum class Lifecycle { created, configured, active, inactive, finalized, error };
const char* to_string(Lifecycle s);

// A configuration error: the node cannot be set up with these parameters (bad file, bad model).
// Distinct from runtime failures thrown from process() (STYLE: errors of different kinds).
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Validated parameters with every default filled in and path parameters made absolute.
class Params {
 public:
  Params() = default;
  explicit Params(json values) : values_(std::move(values)) {}
  template <class T>
  T get(const std::string& name) const {
    return at(name).get<T>();
  }
  const json& at(const std::string& name) const;
  bool has(const std::string& name) const { return values_.contains(name); }
  const json& all() const { return values_; }

 private:
  json values_ = json::object();
};

// What the runtime gives a node before configure(): who it is and the services it may use.
struct NodeEnv {
  std::string id;
  Clock* clock = nullptr;
  EventBus* bus = nullptr;
  std::filesystem::path graph_dir;  // directory of the graph file that declared the node
};

// The view a node has of one wave while process() runs. The runtime and the test harness fill it.
class Context {
 public:
  Context(const NodeSpec& spec, std::span<const Packet> inputs, std::span<Packet> outputs, MetaPtr meta,
          std::vector<Event>* events, double now, const Origin* origins = nullptr)
      : spec_(&spec), inputs_(inputs), outputs_(outputs), meta_(std::move(meta)), events_(events), now_(now),
        origins_(origins) {}

  // The value on an input, or nullptr when the port is absent (a `latest` input before its first
  // packet) or empty this wave.
  template <class T>
  const T* in(In<T> port) const {
    const Packet& p = inputs_[static_cast<size_t>(port.index)];
    if (!p) return nullptr;
    if (const T* v = p.try_as<T>()) return v;
    // Only an `any` output (a gate, a pass-through) can bring the wrong type past validation.
    throw std::runtime_error(wrong_type(port.index, p));
  }
  const Packet& packet(int index) const { return inputs_[static_cast<size_t>(index)]; }
  const Packet& packet(In<AnyPacket> port) const { return packet(port.index); }
  size_t input_count() const { return inputs_.size(); }

  template <class T>
  void out(Out<T> port, T value) {
    auto i = static_cast<size_t>(port.index);
    outputs_[i] = Packet::make<T>(meta(), std::move(value), origins_ ? &origins_[i] : nullptr);
  }
  // Sends a received packet on unchanged (pass-through nodes, gates, sinks that fan out).
  void forward(int out_index, const Packet& p) { outputs_[static_cast<size_t>(out_index)] = p; }
  template <class T>
  void forward(Out<T> port, const Packet& p) {
    forward(port.index, p);
  }

  void emit(std::string name, json payload = json::object());

  // Wave metadata: source, seq, stamp, epoch, capture pose.
  const WaveMeta& wave() const { return *meta_; }
  const MetaPtr& meta() const { return meta_; }
  double now() const { return now_; }
  const NodeSpec& spec() const { return *spec_; }

  // Sources only: set the capture pose of the wave before the first out(), and report the end of
  // the stream (no packets this call, no further calls).
  void set_pose(const Pose& pose);
  void end_of_stream() { eos_ = true; }
  bool eos() const { return eos_; }

 private:
  std::string wrong_type(int index, const Packet& p) const;
  const NodeSpec* spec_;
  std::span<const Packet> inputs_;
  std::span<Packet> outputs_;
  MetaPtr meta_;
  std::vector<Event>* events_;
  double now_;
  const Origin* origins_;  // one per output port
  bool eos_ = false;
};

class Node {
 public:
  virtual ~Node() = default;
  Node() = default;
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  // created → configured: read parameters, load models, allocate. Throw ConfigError on bad input.
  virtual void configure(const Params& params) { (void)params; }
  // A parameter declared `dynamic` changed between two process() calls. Default: configure again.
  virtual void update(const Params& params) { configure(params); }
  virtual void activate() {}
  virtual void deactivate() {}
  virtual void finalize() {}
  // One wave. Throw to report a failure (a cognizant failure): the runtime marks the node `error`,
  // emits node.error and its dependents skip the wave.
  virtual void process(Context& ctx) = 0;
  // Actuators: no fresh command arrived on a deadline input in time, or an emergency stop
  // (`reason` is the input name or "estop"). Hold or stop the device. Never runs concurrently
  // with process() of the same node.
  virtual void safe_action(std::string_view reason) { (void)reason; }
  // Sources: seconds between frames; 0 = as fast as the graph takes them (file sources).
  virtual double period() const { return 0; }

  void attach(NodeEnv env) { env_ = std::move(env); }
  const NodeEnv& env() const { return env_; }
  const std::string& id() const { return env_.id; }

 private:
  NodeEnv env_;
};

}  // namespace fovea
