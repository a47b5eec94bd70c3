#pragma once
// The executable form of a validated graph: nodes by index, input bindings, and per source the
// wave plan (the nodes its packets trigger, in topological order, with predecessor counts).

#include <string>
#include <vector>

#include "engine/graph.hpp"

namespace fovea {

struct InputBinding {
  InputMode mode = InputMode::trigger;
  bool optional = false;
  int from_node = -1;    // -1: unconnected
  int from_port = -1;
  int latest_slot = -1;  // latest inputs: the slot the producer writes
};

struct PlanNode {
  std::string id;
  const NodeSpec* spec = nullptr;
  std::vector<InputBinding> inputs;
  std::vector<std::vector<int>> latest_out;  // per output port: latest slots it feeds
  std::vector<Origin> origins;               // per output port
  int source_index = -1;                     // sources: index into GraphPlan::sources
  int source = -1;                           // a source whose waves trigger this node (sinks may have several)
};

struct SourcePlan {
  std::vector<int> nodes;             // local index → node index; local 0 is the source
  std::vector<int> local_of;          // node index → local index, -1 when not in this plan
  std::vector<int> npred;             // per local: distinct trigger predecessors in the plan
  std::vector<std::vector<int>> succ; // per local: local successors (distinct)
  std::vector<size_t> out_offset;     // per local: first slot in Wave::outputs
  size_t out_total = 0;
};

struct GraphPlan {
  std::vector<PlanNode> nodes;  // in node-id order
  std::vector<SourcePlan> sources;
  int latest_slots = 0;
  int index_of(const std::string& id) const;
};

// `graph` must have passed validate_graph.
GraphPlan make_plan(const GraphSpec& graph, const Registry& registry);

}  // namespace fovea
