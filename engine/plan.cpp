#include "engine/plan.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace fovea {

int GraphPlan::index_of(const std::string& id) const {
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].id == id) return static_cast<int>(i);
  return -1;
}

GraphPlan make_plan(const GraphSpec& graph, const Registry& registry) {
  GraphPlan g;
  std::map<std::string, int> index;
  for (const auto& [id, decl] : graph.nodes) {
    PlanNode pn;
    pn.id = id;
    pn.spec = registry.find(decl.type);
    if (!pn.spec) throw std::logic_error("make_plan: unknown type " + decl.type + " (graph not validated?)");
    for (const auto& p : pn.spec->inputs) pn.inputs.push_back({p.mode, p.optional});
    pn.latest_out.resize(pn.spec->outputs.size());
    for (const auto& o : pn.spec->outputs) pn.origins.push_back({id, o.name});
    index[id] = static_cast<int>(g.nodes.size());
    g.nodes.push_back(std::move(pn));
  }
  // Trigger successors by node, for the wave plans.
  std::vector<std::vector<int>> succ(g.nodes.size());
  for (const auto& e : graph.edges) {
    int from = index.at(e.from.node), to = index.at(e.to.node);
    PlanNode& tn = g.nodes[static_cast<size_t>(to)];
    int in = tn.spec->input_index(e.to.port);
    int out = g.nodes[static_cast<size_t>(from)].spec->output_index(e.from.port);
    InputBinding& b = tn.inputs[static_cast<size_t>(in)];
    b.from_node = from;
    b.from_port = out;
    if (b.mode == InputMode::latest) {
      b.latest_slot = g.latest_slots++;
      g.nodes[static_cast<size_t>(from)].latest_out[static_cast<size_t>(out)].push_back(b.latest_slot);
    } else if (std::find(succ[static_cast<size_t>(from)].begin(), succ[static_cast<size_t>(from)].end(), to) ==
               succ[static_cast<size_t>(from)].end()) {
      succ[static_cast<size_t>(from)].push_back(to);
    }
  }
  for (size_t s = 0; s < g.nodes.size(); ++s) {
    if (g.nodes[s].spec->source == SourceKind::none) continue;
    SourcePlan sp;
    sp.local_of.assign(g.nodes.size(), -1);
    // Nodes reachable along trigger edges; then Kahn's order, ties broken by node index.
    std::set<int> members{static_cast<int>(s)};
    std::vector<int> stack{static_cast<int>(s)};
    while (!stack.empty()) {
      int n = stack.back();
      stack.pop_back();
      for (int m : succ[static_cast<size_t>(n)])
        if (members.insert(m).second) stack.push_back(m);
    }
    std::map<int, int> indeg;
    for (int n : members)
      for (int m : succ[static_cast<size_t>(n)]) ++indeg[m];
    std::set<int> ready{static_cast<int>(s)};
    while (!ready.empty()) {
      int n = *ready.begin();
      ready.erase(ready.begin());
      sp.local_of[static_cast<size_t>(n)] = static_cast<int>(sp.nodes.size());
      sp.nodes.push_back(n);
      for (int m : succ[static_cast<size_t>(n)])
        if (--indeg[m] == 0) ready.insert(m);
    }
    size_t n = sp.nodes.size();
    sp.npred.assign(n, 0);
    sp.succ.resize(n);
    sp.out_offset.resize(n);
    for (size_t l = 0; l < n; ++l) {
      int node = sp.nodes[l];
      sp.out_offset[l] = sp.out_total;
      sp.out_total += g.nodes[static_cast<size_t>(node)].spec->outputs.size();
      for (int m : succ[static_cast<size_t>(node)]) {
        int lm = sp.local_of[static_cast<size_t>(m)];
        sp.succ[l].push_back(lm);
        ++sp.npred[static_cast<size_t>(lm)];
      }
      if (l > 0) g.nodes[static_cast<size_t>(node)].source = static_cast<int>(s);
    }
    g.nodes[s].source = static_cast<int>(s);
    g.nodes[s].source_index = static_cast<int>(g.sources.size());
    g.sources.push_back(std::move(sp));
  }
  return g;
}

}  // namespace fovea
