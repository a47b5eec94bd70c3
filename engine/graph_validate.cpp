// Graph validation (DESIGN §4–5): every problem at once, each with its file, JSON pointer and a
// sentence, before anything runs.
#include <algorithm>
#include <functional>

#include "engine/graph.hpp"
#include "engine/params.hpp"

namespace fovea {

namespace {

template <class V>
std::vector<std::string> names(const V& v) {
  std::vector<std::string> out;
  for (const auto& x : v) out.push_back(x.name);
  return out;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s.empty() ? "none" : s;
}

void check_params(NodeDecl& n, const NodeSpec& spec, Diagnostics& errors) {
  auto origin = [&](const std::string& key) {
    auto o = n.param_origin.find(key);
    return o != n.param_origin.end() ? o->second
                                     : ParamOrigin{n.file, n.pointer + "/params/" + pointer_escape(key), n.base_dir};
  };
  n.params = complete_params(spec, n.params, origin, n.file, n.pointer, errors);
}

// What the parameters name (NodeSpec::check): run only on parameters that passed their own
// checks. A problem inside a model file keeps that file and says which node uses it; one in the
// parameters is placed under the node.
void check_named(const std::string& id, const NodeDecl& n, const NodeSpec& spec, Diagnostics& errors) {
  Diagnostics found;
  try {
    found = spec.check(n.params, n.base_dir);
  } catch (const std::exception& e) {
    found.push_back({n.file, n.pointer + "/params", e.what()});
  }
  for (auto& d : found) {
    if (d.file.empty()) {
      d.file = n.file;
      d.pointer = n.pointer + d.pointer;
    } else if (d.file != n.file) {
      d.message += " (used by " + spec.type + " \"" + id + "\" of " + n.file + ")";
    }
    errors.push_back(std::move(d));
  }
}

// Exclusive resources (a device, the PTU): "${param}" in a spec's resource names expands to that
// parameter's value; two nodes of one graph may not hold the same resource.
void check_resources(const GraphSpec& g, const std::map<std::string, const NodeSpec*>& specs, Diagnostics& errors) {
  std::map<std::string, std::string> holder;
  for (const auto& [id, spec] : specs) {
    const NodeDecl& n = g.nodes.at(id);
    for (std::string name : spec->resources) {
      for (size_t at = name.find("${"); at != std::string::npos; at = name.find("${", at)) {
        size_t end = name.find('}', at);
        if (end == std::string::npos) break;
        std::string key = name.substr(at + 2, end - at - 2);
        const json v = n.params.value(key, json());
        std::string text = v.is_string() ? v.get<std::string>() : v.dump();
        name.replace(at, end - at + 1, text);
        at += text.size();
      }
      auto [it, fresh] = holder.emplace(name, id);
      if (!fresh)
        errors.push_back({n.file, n.pointer,
                          "resource \"" + name + "\" is claimed by nodes " + it->second + " and " + id +
                              "; a device can have one node"});
    }
  }
}

}  // namespace

Diagnostics validate_graph(GraphSpec& g, const Registry& registry) {
  Diagnostics errors;
  std::map<std::string, const NodeSpec*> specs;
  for (auto& [id, n] : g.nodes) {
    const NodeSpec* spec = registry.find(n.type);
    if (!spec) {
      errors.push_back({n.file, n.pointer + "/type",
                        "unknown node type \"" + n.type + "\"" + did_you_mean(n.type, registry.type_names()) +
                            "; `fovea ops` lists the types"});
      continue;
    }
    specs[id] = spec;
    const size_t before = errors.size();
    check_params(n, *spec, errors);
    if (spec->check && errors.size() == before) check_named(id, n, *spec, errors);
  }

  // Edges: endpoints exist, types match, one edge per input.
  std::vector<std::string> node_ids;  // for did-you-mean hints on edges
  for (const auto& [id, _] : g.nodes) node_ids.push_back(id);
  std::map<std::string, const EdgeDecl*> into;  // "node.port" of an input → its edge
  std::vector<const EdgeDecl*> trigger_edges;
  // Inputs (and nodes, when the port itself is unknown) whose edge was rejected: they look
  // unconnected below, but saying so again would bury the first cause (STYLE: no cascades).
  std::set<std::string> rejected_inputs, rejected_nodes;
  auto reject = [&](const EdgeDecl& e, const PortSpec* in) {
    if (in) rejected_inputs.insert(e.to.str());
    else rejected_nodes.insert(e.to.node);
  };
  for (const auto& e : g.edges) {
    auto fs = specs.find(e.from.node), ts = specs.find(e.to.node);
    bool ok = true;
    if (!g.nodes.contains(e.from.node)) {
      errors.push_back(
          {e.file, e.pointer + "/0", "no node \"" + e.from.node + "\"" + did_you_mean(e.from.node, node_ids)});
      ok = false;
    }
    if (!g.nodes.contains(e.to.node)) {
      errors.push_back({e.file, e.pointer + "/1", "no node \"" + e.to.node + "\"" + did_you_mean(e.to.node, node_ids)});
      ok = false;
    }
    if (!ok || fs == specs.end() || ts == specs.end()) {
      reject(e, ts == specs.end() ? nullptr : ts->second->input(e.to.port));
      continue;
    }
    const PortSpec* out = fs->second->output(e.from.port);
    const PortSpec* in = ts->second->input(e.to.port);
    if (!out) {
      errors.push_back({e.file, e.pointer + "/0",
                        fs->second->type + " has no output \"" + e.from.port + "\"" +
                            did_you_mean(e.from.port, names(fs->second->outputs)) +
                            " (outputs: " + join(names(fs->second->outputs)) + ")"});
    }
    if (!in) {
      errors.push_back({e.file, e.pointer + "/1",
                        ts->second->type + " has no input \"" + e.to.port + "\"" +
                            did_you_mean(e.to.port, names(ts->second->inputs)) +
                            " (inputs: " + join(names(ts->second->inputs)) + ")"});
    }
    if (!out || !in) {
      reject(e, in);
      continue;
    }
    if (!port_types_compatible(out->type, in->type)) {
      errors.push_back(
          {e.file, e.pointer,
           "type mismatch: " + e.from.str() + " is " + out->type + " but " + e.to.str() + " takes " + in->type});
      reject(e, in);
      continue;
    }
    auto [it, fresh] = into.emplace(e.to.str(), &e);
    if (!fresh) {
      errors.push_back({e.file, e.pointer,
                        "input " + e.to.str() + " already has an edge from " + it->second->from.str() + " (" +
                            it->second->pointer + "); an input takes one edge"});
      continue;
    }
    if (in->mode == InputMode::trigger) {
      if (ts->second->source != SourceKind::none) {
        errors.push_back({e.file, e.pointer, e.to.str() + " is an input of a source; sources take latest inputs only"});
        continue;
      }
      trigger_edges.push_back(&e);
    }
  }

  // Every non-source node needs its required trigger inputs, and at least one trigger input.
  for (const auto& [id, spec] : specs) {
    if (spec->source != SourceKind::none) continue;
    const NodeDecl& n = g.nodes.at(id);
    bool any = false, rejected = rejected_nodes.contains(id);
    for (const auto& p : spec->inputs) {
      bool connected = into.contains(id + "." + p.name);
      bool was_rejected = rejected || rejected_inputs.contains(id + "." + p.name);
      if (p.mode == InputMode::trigger) any = any || connected || was_rejected;
      if (!connected && !was_rejected && !p.optional && p.mode == InputMode::trigger)
        errors.push_back(
            {n.file, n.pointer, "input \"" + p.name + "\" of " + spec->type + " (" + id + ") is not connected"});
    }
    if (!any && !spec->inputs.empty() && !spec->standby &&
        std::none_of(spec->inputs.begin(), spec->inputs.end(),
                     [](const PortSpec& p) { return p.mode == InputMode::trigger && !p.optional; }))
      errors.push_back({n.file, n.pointer, "node " + id + " has no connected trigger input, so it would never run"});
    if (spec->inputs.empty())
      errors.push_back({n.file, n.pointer, "node " + id + " (" + spec->type + ") is neither a source nor has inputs"});
  }

  // Trigger cycles, then one source per node (DESIGN §5).
  std::map<std::string, std::vector<const EdgeDecl*>> preds;
  for (const auto* e : trigger_edges) preds[e->to.node].push_back(e);
  std::map<std::string, int> mark;  // 0 new, 1 on stack, 2 done
  std::map<std::string, std::set<std::string>> sources;
  std::vector<std::string> path;
  bool cyclic = false;
  std::function<void(const std::string&)> visit = [&](const std::string& id) {
    mark[id] = 1;
    path.push_back(id);
    auto sp = specs.find(id);
    if (sp != specs.end() && sp->second->source != SourceKind::none) sources[id].insert(id);
    for (const auto* e : preds[id]) {
      const std::string& p = e->from.node;
      if (mark[p] == 1) {
        if (!cyclic) {
          // path runs against the edges (a node, then its predecessor, ...): print it forwards.
          auto start = std::find(path.begin(), path.end(), p);
          std::string chain = p;
          for (auto it = path.rbegin(); it != path.rend() && &*it != &*start; ++it) chain += " → " + *it;
          chain += " → " + p;
          errors.push_back(
              {e->file, e->pointer, "cycle of trigger edges: " + chain + "; make one edge of the loop a latest input"});
        }
        cyclic = true;
        continue;
      }
      if (mark[p] == 0) visit(p);
      sources[id].insert(sources[p].begin(), sources[p].end());
    }
    path.pop_back();
    mark[id] = 2;
  };
  for (const auto& [id, _] : specs)
    if (mark[id] == 0) visit(id);
  // A node with a required trigger input runs in the waves of that input's source, so all its
  // trigger inputs must come from the same sources. A node whose trigger inputs are all optional
  // (a sink) may take them from several sources: it runs in each one's waves (DESIGN §5).
  if (!cyclic)
    for (const auto& [id, in_edges] : preds) {
      auto sp = specs.find(id);
      if (sp == specs.end()) continue;
      const EdgeDecl* required = nullptr;
      for (const auto* e : in_edges) {
        const PortSpec* p = sp->second->input(e->to.port);
        if (p && !p->optional) required = required ? required : e;
      }
      if (!required) continue;
      const auto& want = sources[required->from.node];
      for (const auto* e : in_edges) {
        if (sources[e->from.node] == want) continue;
        const NodeDecl& n = g.nodes.at(id);
        std::vector<std::string> a(want.begin(), want.end()),
            b(sources[e->from.node].begin(), sources[e->from.node].end());
        errors.push_back({n.file, n.pointer,
                          "trigger inputs of " + id + " come from different sources: " + required->to.port + " from " +
                              join(a) + ", " + e->to.port + " from " + join(b) +
                              "; inputs fed by another source must be latest"});
        break;
      }
    }
  check_resources(g, specs, errors);
  return errors;
}

}  // namespace fovea
