// Transactions on the running graph (DESIGN §6): validate against the running graph → prepare new
// nodes on the caller's thread while the old graph keeps running → commit between two waves, all
// or nothing. A commit closes the admission gate, waits until the waves in flight are published
// (they finish under the old graph), swaps the generation under gen_mu, and reopens the gate:
// no wave ever sees two configurations, so no output is torn.
#include <spdlog/spdlog.h>

#include <algorithm>

#include "engine/edit_apply.hpp"
#include "engine/runtime_impl.hpp"

namespace fovea {

namespace {

// The edit that introduced or last changed `id` (configure/activate failures name it).
int edit_for(const std::vector<Edit>& edits, const std::string& id) {
  for (size_t i = edits.size(); i-- > 0;) {
    const Edit& e = edits[i];
    if (e.op == Edit::Op::apply || e.id == id) return static_cast<int>(i);
  }
  return -1;
}

json diff_json(const GraphDiff& d, const std::vector<std::string>& reset, const std::map<std::string, std::string>& lifecycle,
               const GraphSpec& from, const GraphSpec& to) {
  json j = {{"added", d.added}, {"removed", d.removed}, {"replaced", json::array()}, {"reset", reset},
            {"updated", json::array()}, {"connected", d.connected}, {"disconnected", d.disconnected},
            {"lifecycle", json::array()}};
  for (const auto& id : d.replaced)
    if (std::find(reset.begin(), reset.end(), id) == reset.end()) j["replaced"].push_back(id);
  for (const auto& id : d.updated) {
    json changed = json::object();
    const json& a = from.nodes.at(id).params;
    for (const auto& [k, v] : to.nodes.at(id).params.items())
      if (a.value(k, json()) != v) changed[k] = v;
    j["updated"].push_back({{"node", id}, {"params", changed}});
  }
  for (const auto& [id, s] : lifecycle) j["lifecycle"].push_back({{"node", id}, {"state", s}});
  return j;
}

}  // namespace

TxResult Runtime::Impl::transact(const std::vector<Edit>& edits, const TxOptions& options) {
  std::lock_guard tx(tx_mu);  // the graph changes only under tx_mu: reading it here is safe
  TxOptions o = options;
  if (o.base_dir.empty())
    o.base_dir = graph.file.empty() ? std::filesystem::current_path() : std::filesystem::absolute(graph.file).parent_path();
  TxResult r;
  r.dry_run = o.dry_run;
  r.epoch = epoch.load();

  // 1. Validate: each edit against the state the earlier ones produced, then the whole graph.
  EditOutcome out = apply_edits(graph, edits, registry, o);
  if (!out.ok()) {
    r.code = out.code;
    r.failed_edit = out.failed_edit;
    r.errors = std::move(out.errors);
    return r;
  }
  GraphDiff d = diff_graphs(graph, out.graph, registry);
  std::vector<std::string> reset;  // "reset" requests: a fresh instance, same parameters
  for (auto it = out.lifecycle.begin(); it != out.lifecycle.end();) {
    const std::string& id = it->first;
    bool fresh = std::find(d.added.begin(), d.added.end(), id) != d.added.end() ||
                 std::find(d.replaced.begin(), d.replaced.end(), id) != d.replaced.end();
    if (it->second == "reset") {
      if (!fresh) {
        d.replaced.push_back(id);
        std::erase(d.updated, id);
      }
      reset.push_back(id);
      it = out.lifecycle.erase(it);
    } else {
      ++it;
    }
  }
  r.diff = diff_json(d, reset, out.lifecycle, graph, out.graph);
  if (o.dry_run) {
    r.ok = true;
    return r;
  }
  if (d.empty() && out.lifecycle.empty() && reset.empty()) {  // nothing to do: no new epoch
    r.ok = true;
    r.diff["epoch"] = r.epoch;
    return r;
  }

  // 2. Prepare, off the hot path: construct and configure every new instance.
  std::map<std::string, std::unique_ptr<Node>> fresh;
  auto discard = [&] {
    for (auto& [id, n] : fresh) {
      try {
        n->finalize();
      } catch (...) {
      }
    }
  };
  std::vector<std::string> to_create = d.added;
  to_create.insert(to_create.end(), d.replaced.begin(), d.replaced.end());
  for (const auto& id : to_create) {
    const NodeDecl& decl = out.graph.nodes.at(id);
    try {
      auto node = registry.create(decl.type);
      node->attach({id, clock, &bus, decl.base_dir});
      node->configure(Params(decl.params));
      fresh.emplace(id, std::move(node));
    } catch (const std::exception& e) {
      discard();
      r.code = "invalid_graph";
      r.failed_edit = edit_for(edits, id);
      r.errors.push_back({decl.file, decl.pointer, id + " (" + decl.type + "): configure failed: " + e.what()});
      return r;
    }
  }

  // 3. Commit at a wave boundary.
  {
    std::lock_guard lock(flow_mu);
    holding = true;
  }
  notify_flow();
  std::unique_lock g(gen_mu);
  {
    std::unique_lock lock(flow_mu);
    flow_cv.wait(lock, [&] { return idle_locked(); });
  }
  auto reopen = [&] {
    {
      std::lock_guard lock(flow_mu);
      holding = false;
      ++generation;
    }
    g.unlock();
    notify_flow();
    clock->wake();
    pump();
  };

  std::map<std::string, int> old_index;
  for (size_t i = 0; i < plan.nodes.size(); ++i) old_index[plan.nodes[i].id] = static_cast<int>(i);
  bool live = is_running.load();
  // Every step that succeeded registers its inverse: a failure undoes them in reverse order.
  std::vector<std::function<void()>> undo;
  auto fail = [&](const std::string& id, const std::string& what) {
    for (auto it = undo.rbegin(); it != undo.rend(); ++it) {
      try {
        (*it)();
      } catch (const std::exception& e) {
        spdlog::error("rollback: {}", e.what());
      }
    }
    reopen();
    discard();
    const NodeDecl& decl = out.graph.nodes.at(id);
    r.code = "invalid_graph";
    r.failed_edit = edit_for(edits, id);
    r.errors.push_back({decl.file, decl.pointer, id + ": " + what});
    return r;
  };
  auto running_state = [&](int i) {
    Lifecycle s = state[static_cast<size_t>(i)]->state.load();
    return s == Lifecycle::active || s == Lifecycle::error;
  };

  // Old instances leave first (a device is released before its new owner opens it).
  std::vector<std::string> leaving = d.removed;
  leaving.insert(leaving.end(), d.replaced.begin(), d.replaced.end());
  for (const auto& id : leaving) {
    int i = old_index.at(id);
    if (!running_state(i)) continue;
    Lifecycle before = state[static_cast<size_t>(i)]->state.load();
    try {
      nodes[static_cast<size_t>(i)]->deactivate();
    } catch (const std::exception& e) {
      spdlog::warn("{}: deactivate failed: {}", id, e.what());
    }
    state[static_cast<size_t>(i)]->state = Lifecycle::inactive;
    undo.emplace_back([this, i, before] {
      nodes[static_cast<size_t>(i)]->activate();
      state[static_cast<size_t>(i)]->state = before;
    });
  }
  // Dynamic parameters: update() keeps the node's state.
  for (const auto& id : d.updated) {
    int i = old_index.at(id);
    json before = graph.nodes.at(id).params;
    try {
      nodes[static_cast<size_t>(i)]->update(Params(out.graph.nodes.at(id).params));
    } catch (const std::exception& e) {
      return fail(id, std::string("update failed: ") + e.what());
    }
    undo.emplace_back([this, i, before] { nodes[static_cast<size_t>(i)]->update(Params(before)); });
  }
  // Lifecycle requests on kept nodes.
  for (const auto& [id, want] : out.lifecycle) {
    if (fresh.contains(id)) continue;  // applied to the new instance below
    int i = old_index.at(id);
    NodeState& st = *state[static_cast<size_t>(i)];
    Lifecycle before = st.state.load();
    if (want == "inactive" && running_state(i)) {
      try {
        nodes[static_cast<size_t>(i)]->deactivate();
      } catch (const std::exception& e) {
        return fail(id, std::string("deactivate failed: ") + e.what());
      }
      st.state = Lifecycle::inactive;
      undo.emplace_back([this, i, before] {
        nodes[static_cast<size_t>(i)]->activate();
        state[static_cast<size_t>(i)]->state = before;
      });
    } else if (want == "active" && before == Lifecycle::error) {
      st.state = Lifecycle::active;  // the node still runs: clearing the error is all a reset needs
      undo.emplace_back([this, i, before] { state[static_cast<size_t>(i)]->state = before; });
    } else if (want == "active" && (before == Lifecycle::inactive || before == Lifecycle::configured) && live) {
      try {
        nodes[static_cast<size_t>(i)]->activate();
      } catch (const std::exception& e) {
        return fail(id, std::string("activate failed: ") + e.what());
      }
      st.state = Lifecycle::active;
      arm_deadlines(static_cast<size_t>(i), clock->now());
      undo.emplace_back([this, i, before] {
        nodes[static_cast<size_t>(i)]->deactivate();
        state[static_cast<size_t>(i)]->state = before;
      });
    }
  }
  // New instances start (unless asked to stay inactive).
  std::map<std::string, Lifecycle> fresh_state;
  for (auto& [id, n] : fresh) {
    auto want = out.lifecycle.find(id);
    bool stay = want != out.lifecycle.end() && want->second == "inactive";
    fresh_state[id] = stay ? Lifecycle::inactive : Lifecycle::configured;
    if (!live || stay) continue;
    try {
      n->activate();
    } catch (const std::exception& e) {
      return fail(id, std::string("activate failed: ") + e.what());
    }
    fresh_state[id] = Lifecycle::active;
    Node* raw = n.get();
    undo.emplace_back([raw] { raw->deactivate(); });
  }

  // Nothing can fail from here on: build the new generation.
  GraphPlan next_plan = make_plan(out.graph, registry);
  std::vector<std::unique_ptr<Node>> next_nodes(next_plan.nodes.size());
  std::vector<std::unique_ptr<NodeState>> next_state(next_plan.nodes.size());
  std::vector<std::unique_ptr<Node>> leaving_nodes;
  std::set<std::string> kept;  // same instance, same configuration: its latest values stay valid
  for (size_t i = 0; i < next_plan.nodes.size(); ++i) {
    const std::string& id = next_plan.nodes[i].id;
    if (auto f = fresh.find(id); f != fresh.end()) {
      next_nodes[i] = std::move(f->second);
      continue;  // state made by install_generation
    }
    int oi = old_index.at(id);
    next_nodes[i] = std::move(nodes[static_cast<size_t>(oi)]);
    next_state[i] = std::move(state[static_cast<size_t>(oi)]);
    if (std::find(d.updated.begin(), d.updated.end(), id) == d.updated.end()) kept.insert(id);
  }
  for (auto& n : nodes)
    if (n) leaving_nodes.push_back(std::move(n));
  // Latest values of kept producers carry over, so a sample-and-hold input (the PTU state) is
  // not absent after every behaviour switch.
  std::map<std::string, Packet> held;
  for (const auto& pn : plan.nodes) {
    if (!kept.contains(pn.id)) continue;
    for (size_t port = 0; port < pn.latest_out.size(); ++port)
      if (!pn.latest_out[port].empty()) held[pn.id + "." + std::to_string(port)] = latest[static_cast<size_t>(pn.latest_out[port][0])]->packet;
  }
  std::vector<std::unique_ptr<LatestSlot>> next_latest;
  for (int i = 0; i < next_plan.latest_slots; ++i) next_latest.push_back(std::make_unique<LatestSlot>());
  for (const auto& pn : next_plan.nodes)
    for (size_t port = 0; port < pn.latest_out.size(); ++port)
      if (auto h = held.find(pn.id + "." + std::to_string(port)); h != held.end())
        for (int slot : pn.latest_out[port]) next_latest[static_cast<size_t>(slot)]->packet = h->second;

  graph = std::move(out.graph);
  plan = std::move(next_plan);
  nodes = std::move(next_nodes);
  state = std::move(next_state);
  latest = std::move(next_latest);
  install_generation();
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    auto f = fresh_state.find(plan.nodes[i].id);
    if (f == fresh_state.end()) continue;
    state[i]->state = f->second;
    if (f->second == Lifecycle::active) arm_deadlines(i, clock->now());
  }
  uint64_t new_epoch = epoch.load() + 1;
  epoch = new_epoch;

  // Sources follow their nodes: threads of leaving instances stop, kept ones learn their index.
  std::vector<std::unique_ptr<SourceThread>> retired;
  for (auto it = source_threads.begin(); it != source_threads.end();) {
    int i = plan.index_of(it->first);
    if (i < 0 || nodes[static_cast<size_t>(i)].get() != it->second->node) {
      it->second->stop = true;
      retired.push_back(std::move(it->second));
      it = source_threads.erase(it);
    } else {
      it->second->index = i;
      ++it;
    }
  }
  {
    std::lock_guard lock(flow_mu);
    std::erase_if(pulled, [&](PulledSource& p) {
      int i = plan.index_of(p.id);
      if (i < 0 || fresh_state.contains(p.id)) return true;
      p.node = i;
      return false;
    });
  }
  for (auto it = det.begin(); it != det.end();) {
    if (plan.index_of(it->first) < 0 || fresh_state.contains(it->first)) it = det.erase(it);
    else ++it;
  }
  bool threaded;
  {
    std::lock_guard lock(flow_mu);
    threaded = threaded_running;
  }
  if (threaded) start_sources_locked();
  r.ok = true;
  r.epoch = new_epoch;
  r.diff["epoch"] = new_epoch;
  json payload = r.diff;
  reopen();

  // After the commit, outside every lock: old instances end, the change is announced.
  for (auto& t : retired) t->thread.join();
  for (auto& n : leaving_nodes) {
    try {
      n->finalize();
    } catch (const std::exception& e) {
      spdlog::warn("{}: finalize failed: {}", n->id(), e.what());
    }
  }
  leaving_nodes.clear();
  if (live) start_watchdog();
  Event e;
  e.name = "graph.changed";
  e.node = "engine";
  e.payload = std::move(payload);
  publish_now(std::move(e));
  return r;
}

std::optional<json> Runtime::Impl::describe(const std::string& id) const {
  std::shared_lock g(gen_mu);
  int i = plan.index_of(id);
  if (i < 0) return std::nullopt;
  const PlanNode& pn = plan.nodes[static_cast<size_t>(i)];
  const NodeState& st = *state[static_cast<size_t>(i)];
  json inputs = json::array(), outputs = json::array();
  for (size_t k = 0; k < pn.spec->inputs.size(); ++k) {
    json in = {{"port", pn.spec->inputs[k].name}, {"from", nullptr}};
    for (const auto& e : graph.edges)
      if (e.to.node == id && e.to.port == pn.spec->inputs[k].name) in["from"] = e.from.str();
    inputs.push_back(in);
  }
  for (const auto& o : pn.spec->outputs) {
    json to = json::array();
    for (const auto& e : graph.edges)
      if (e.from.node == id && e.from.port == o.name) to.push_back(e.to.str());
    outputs.push_back({{"port", o.name}, {"to", to}});
  }
  json j = {{"id", id},
            {"type", pn.spec->type},
            {"state", to_string(st.state.load())},
            {"params", graph.nodes.at(id).params},
            {"inputs", inputs},
            {"outputs", outputs},
            {"epoch", epoch.load()},
            {"stats",
             {{"calls", st.calls.load()},
              {"skips", st.skips.load()},
              {"errors", st.errors.load()},
              {"drops", st.drops.load()},
              {"mean_ms", st.hist.mean() * 1e3},
              {"p99_ms", st.hist.quantile(0.99) * 1e3}}},
            {"spec", pn.spec->to_json()}};
  std::lock_guard lock(error_mu);
  if (!st.last_error.empty()) j["last_error"] = st.last_error;
  return j;
}

}  // namespace fovea
