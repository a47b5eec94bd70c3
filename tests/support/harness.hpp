#pragma once
// Black-box node harness (STYLE §6, after GstHarness / MediaPipe's CalculatorRunner): build one
// node from the registry with checked parameters, push packets into its inputs, step it on a
// manual clock, read what it output and which events it emitted.

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/node.hpp"
#include "engine/registry.hpp"

namespace fovea::testing {

class NodeHarness {
 public:
  // Throws std::invalid_argument with every parameter problem when `params` do not validate.
  NodeHarness(const Registry& registry, const std::string& type, json params = json::object(),
              std::filesystem::path base_dir = std::filesystem::current_path());
  ~NodeHarness();

  // Queue a value for an input. Trigger inputs are consumed by the next step(); latest inputs
  // keep their value until replaced.
  template <class T>
  void push(const std::string& input, T value) {
    push_packet(input, Packet::make<T>(next_meta(), std::move(value)));
  }
  void push_packet(const std::string& input, Packet p);
  void clear_input(const std::string& input);

  // Runs process() once (one wave). Returns false when the node threw; error() has the message.
  bool step();
  // Sources: steps until end_of_stream or `max` waves; returns the number of waves that produced.
  int run_source(int max);
  bool eos() const { return eos_; }
  const std::string& error() const { return error_; }

  // Outputs of the last step (empty packet when the port produced nothing).
  const Packet& output(const std::string& port) const;
  template <class T>
  const T* out(const std::string& port) const {
    const Packet& p = output(port);
    return p ? &p.as<T>() : nullptr;
  }
  // Events emitted during the last step, and all of them since construction.
  const std::vector<Event>& events() const { return last_events_; }
  const std::vector<Event>& all_events() const { return all_events_; }

  void set_param(const std::string& name, json value);  // checked; calls update()
  ManualClock& clock() { return clock_; }
  EventBus& bus() { return bus_; }
  Node& node() { return *node_; }
  const NodeSpec& spec() const { return *spec_; }
  int64_t seq() const { return seq_; }

 private:
  MetaPtr next_meta() const;
  // The clock and bus outlive the node, which may hold a subscription on the bus.
  ManualClock clock_;
  EventBus bus_;
  const NodeSpec* spec_;
  std::unique_ptr<Node> node_;
  json params_;
  std::filesystem::path base_dir_;
  std::vector<Packet> inputs_, outputs_;
  std::vector<Origin> origins_;
  std::vector<Event> last_events_, all_events_;
  int64_t seq_ = 0;
  bool eos_ = false;
  std::string error_;
};

// How many of `events` are named `name`.
inline int count_events(const std::vector<Event>& events, const std::string& name) {
  int n = 0;
  for (const auto& e : events) n += e.name == name;
  return n;
}

}  // namespace fovea::testing
