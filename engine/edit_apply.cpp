// Edits applied to a copy of a graph (DESIGN §6): every edit is checked against the state the
// earlier edits produced, so an error names the edit that caused it; the result is then
// validated as a whole, like a graph file.
#include "engine/edit_apply.hpp"

#include <algorithm>

#include "engine/params.hpp"

namespace fovea {

namespace fs = std::filesystem;

namespace {

std::string edge_key(const PortRef& from, const PortRef& to) { return from.str() + "->" + to.str(); }

std::vector<std::string> ids_of(const GraphSpec& g) {
  std::vector<std::string> v;
  for (const auto& [id, _] : g.nodes) v.push_back(id);
  return v;
}

struct Applier {
  const Registry& registry;
  const TxOptions& opt;
  EditOutcome& out;
  std::string ptr;  // "/edits/<i>"
  int index = 0;

  bool fail(const std::string& code, const std::string& where, std::string message) {
    out.errors.push_back({"", ptr + where, std::move(message)});
    if (out.code.empty()) out.code = code, out.failed_edit = index;
    return false;
  }

  NodeDecl* node(const std::string& id, const char* key) {
    auto it = out.graph.nodes.find(id);
    if (it == out.graph.nodes.end()) {
      fail("not_found", std::string("/") + key, "no node \"" + id + "\"" + did_you_mean(id, ids_of(out.graph)));
      return nullptr;
    }
    return &it->second;
  }

  bool add_node(const Edit& e) {
    if (out.graph.nodes.contains(e.id)) return fail("conflict", "/id", "a node \"" + e.id + "\" already exists");
    const NodeSpec* spec = registry.find(e.type);
    if (!spec)
      return fail("invalid_graph", "/type",
                  "unknown node type \"" + e.type + "\"" + did_you_mean(e.type, registry.type_names()));
    Diagnostics errs;
    json params = complete_params(*spec, e.params, opt.base_dir, "", ptr + "/params", errs);
    if (!errs.empty()) {
      for (auto& d : errs) out.errors.push_back(std::move(d));
      if (out.code.empty()) out.code = "invalid_graph", out.failed_edit = index;
      return false;
    }
    NodeDecl d;
    d.id = e.id;
    d.type = e.type;
    d.params = std::move(params);
    d.pointer = ptr;
    d.base_dir = opt.base_dir;
    out.graph.nodes.emplace(e.id, std::move(d));
    return true;
  }

  bool remove_node(const Edit& e) {
    if (!node(e.id, "id")) return false;
    out.graph.nodes.erase(e.id);
    // Its edges go with it: a node cannot be removed without unplugging it.
    std::erase_if(out.graph.edges, [&](const EdgeDecl& x) { return x.from.node == e.id || x.to.node == e.id; });
    out.lifecycle.erase(e.id);
    return true;
  }

  bool connect(const Edit& e) {
    NodeDecl* a = node(e.from.node, "from");
    NodeDecl* b = a ? node(e.to.node, "to") : nullptr;
    if (!a || !b) return false;
    const NodeSpec* sa = registry.find(a->type);
    const NodeSpec* sb = registry.find(b->type);
    const PortSpec* o = sa->output(e.from.port);
    const PortSpec* in = sb->input(e.to.port);
    if (!o) return fail("not_found", "/from", a->type + " has no output \"" + e.from.port + "\"");
    if (!in) return fail("not_found", "/to", b->type + " has no input \"" + e.to.port + "\"");
    if (!port_types_compatible(o->type, in->type))
      return fail("invalid_graph", "", "type mismatch: " + e.from.str() + " is " + o->type + " but " + e.to.str() + " takes " + in->type);
    for (const auto& x : out.graph.edges)
      if (x.to.node == e.to.node && x.to.port == e.to.port)
        return fail("conflict", "/to", "input " + e.to.str() + " already has an edge from " + x.from.str() + "; disconnect it first");
    out.graph.edges.push_back({e.from, e.to, "", ptr});
    return true;
  }

  bool disconnect(const Edit& e) {
    auto it = std::find_if(out.graph.edges.begin(), out.graph.edges.end(), [&](const EdgeDecl& x) {
      return x.from.str() == e.from.str() && x.to.str() == e.to.str();
    });
    if (it == out.graph.edges.end()) return fail("not_found", "", "no edge " + edge_key(e.from, e.to));
    out.graph.edges.erase(it);
    return true;
  }

  bool set_param(const Edit& e) {
    NodeDecl* n = node(e.id, "node");
    if (!n) return false;
    const NodeSpec* spec = registry.find(n->type);
    const ParamSpec* p = spec->param(e.param);
    if (!p) {
      std::vector<std::string> names;
      for (const auto& q : spec->params) names.push_back(q.name);
      return fail("not_found", "/param", n->type + " has no parameter \"" + e.param + "\"" + did_you_mean(e.param, names));
    }
    if (std::string why = check_param_value(*p, e.value); !why.empty()) return fail("invalid_graph", "/value", why);
    n->params[e.param] = p->type == ParamType::path ? json(resolve_path(e.value.get<std::string>(), opt.base_dir)) : e.value;
    return true;
  }

  bool set_lifecycle(const Edit& e) {
    if (!node(e.id, "node")) return false;
    out.lifecycle[e.id] = e.state;
    return true;
  }

  bool apply(const Edit& e) {
    LoadResult r;
    LoadOptions load{out.graph.args, {}};
    for (const auto& [name, value] : e.args.items()) load.args[name] = value;
    if (e.spec) {
      r.graph = *e.spec;
    } else if (!e.path.empty()) {
      fs::path file = fs::path(e.path).is_absolute() ? fs::path(e.path) : opt.base_dir / e.path;
      if (!opt.allowed_roots.empty() && !path_inside(file, opt.allowed_roots))
        return fail("forbidden", "/path", "\"" + e.path + "\" is outside the allowed directories");
      r = load_graph_file(file, load);
    } else {
      r = load_graph_text(e.graph.dump(), "<request>", opt.base_dir, load);
    }
    if (!r.ok()) {
      for (auto& d : r.errors) {
        if (d.file == "<request>") d.file.clear(), d.pointer = ptr + "/graph" + d.pointer;
        out.errors.push_back(std::move(d));
      }
      if (out.code.empty()) out.code = "invalid_graph", out.failed_edit = index;
      return false;
    }
    for (auto& [id, n] : r.graph.nodes)
      if (n.file == "<request>") n.file.clear(), n.pointer = ptr + "/graph" + n.pointer;
    for (auto& x : r.graph.edges)
      if (x.file == "<request>") x.file.clear(), x.pointer = ptr + "/graph" + x.pointer;
    if (!opt.allowed_roots.empty())
      for (const auto& [id, n] : r.graph.nodes)
        if (!n.file.empty() && !path_inside(n.file, opt.allowed_roots))
          return fail("forbidden", "/path", "included file \"" + n.file + "\" is outside the allowed directories");
    // Lifecycle requests for nodes the new graph keeps stay; the rest go with their nodes.
    std::erase_if(out.lifecycle, [&](const auto& kv) { return !r.graph.nodes.contains(kv.first); });
    // The running graph keeps its file (relative paths of later requests resolve against the
    // served graph's directory, DESIGN §8) and its placeholder values.
    std::string file = out.graph.file;
    auto args = out.graph.args;
    out.graph = std::move(r.graph);
    out.graph.file = file;
    out.graph.args = std::move(args);
    return true;
  }

  bool run(const Edit& e) {
    switch (e.op) {
      case Edit::Op::add_node: return add_node(e);
      case Edit::Op::remove_node: return remove_node(e);
      case Edit::Op::connect: return connect(e);
      case Edit::Op::disconnect: return disconnect(e);
      case Edit::Op::set_param: return set_param(e);
      case Edit::Op::set_lifecycle: return set_lifecycle(e);
      case Edit::Op::apply: return apply(e);
    }
    return false;
  }
};

}  // namespace

bool path_inside(const fs::path& p, const std::vector<fs::path>& roots) {
  std::error_code ec;
  fs::path abs = fs::weakly_canonical(fs::absolute(p, ec), ec);
  if (ec) return false;
  for (const auto& root : roots) {
    fs::path r = fs::weakly_canonical(fs::absolute(root, ec), ec);
    if (ec) continue;
    auto rel = abs.lexically_relative(r);
    if (!rel.empty() && *rel.begin() != ".." && !rel.is_absolute()) return true;
  }
  return false;
}

EditOutcome apply_edits(const GraphSpec& current, const std::vector<Edit>& edits, const Registry& registry,
                        const TxOptions& options) {
  EditOutcome out;
  out.graph = current;
  Applier a{registry, options, out, "", 0};
  for (size_t i = 0; i < edits.size(); ++i) {
    a.ptr = "/edits/" + std::to_string(i);
    a.index = static_cast<int>(i);
    if (!a.run(edits[i])) return out;
  }
  // The whole result, as for a graph file: dangling inputs, cycles, sources, resources.
  Diagnostics errs = validate_graph(out.graph, registry);
  if (!errs.empty()) {
    out.code = "invalid_graph";
    for (size_t i = 0; i < edits.size() && out.failed_edit < 0; ++i) {
      std::string p = "/edits/" + std::to_string(i);
      for (const auto& d : errs)
        if (d.pointer == p || d.pointer.starts_with(p + "/")) out.failed_edit = static_cast<int>(i);
    }
    for (const auto& d : errs)
      if (d.message.find("claimed by") != std::string::npos) out.code = "conflict";
    out.errors = std::move(errs);
    return out;
  }
  if (!options.allowed_roots.empty()) {
    // Path parameters a request sets or adds must stay inside the allowed roots too.
    GraphDiff d = diff_graphs(current, out.graph, registry);
    std::vector<std::string> touched = d.added;
    touched.insert(touched.end(), d.replaced.begin(), d.replaced.end());
    for (const auto& id : touched) {
      const NodeDecl& n = out.graph.nodes.at(id);
      const NodeSpec* spec = registry.find(n.type);
      auto old = current.nodes.find(id);
      for (const auto& p : spec->params) {
        if (p.type != ParamType::path || !n.params.contains(p.name) || !n.params[p.name].is_string()) continue;
        const std::string v = n.params[p.name].get<std::string>();
        if (v.empty() || v == "-") continue;
        if (old != current.nodes.end() && old->second.params.value(p.name, json()) == n.params[p.name]) continue;
        if (!path_inside(v, options.allowed_roots)) {
          out.errors.push_back({"", n.pointer + "/params/" + pointer_escape(p.name),
                                "path \"" + v + "\" of " + id + " is outside the allowed directories"});
          out.code = "forbidden";
        }
      }
    }
  }
  return out;
}

GraphDiff diff_graphs(const GraphSpec& from, const GraphSpec& to, const Registry& registry) {
  GraphDiff d;
  for (const auto& [id, n] : from.nodes)
    if (!to.nodes.contains(id)) d.removed.push_back(id);
  for (const auto& [id, n] : to.nodes) {
    auto it = from.nodes.find(id);
    if (it == from.nodes.end()) {
      d.added.push_back(id);
      continue;
    }
    const NodeDecl& old = it->second;
    if (old.type != n.type) {
      d.replaced.push_back(id);
      continue;
    }
    if (old.params == n.params) continue;
    const NodeSpec* spec = registry.find(n.type);
    bool static_change = false;
    for (const auto& [k, v] : n.params.items()) {
      const ParamSpec* p = spec ? spec->param(k) : nullptr;
      if (old.params.value(k, json()) != v && (!p || !p->dynamic)) static_change = true;
    }
    for (const auto& [k, v] : old.params.items())
      if (!n.params.contains(k)) static_change = true;
    (static_change ? d.replaced : d.updated).push_back(id);
  }
  std::set<std::string> a, b;
  for (const auto& e : from.edges) a.insert(edge_key(e.from, e.to));
  for (const auto& e : to.edges) b.insert(edge_key(e.from, e.to));
  std::set_difference(b.begin(), b.end(), a.begin(), a.end(), std::back_inserter(d.connected));
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(d.disconnected));
  return d;
}

}  // namespace fovea
