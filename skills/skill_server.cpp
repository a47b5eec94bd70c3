#include "skills/skill_server.hpp"

#include <algorithm>
#include <set>

namespace fovea::skills {

namespace fs = std::filesystem;

namespace {

std::string describe(const Diagnostics& d) { return d.empty() ? std::string("unknown problem") : format(d.front()); }

}  // namespace

SkillServer::SkillServer(Runtime& runtime, const fs::path& base, const json& base_args) : rt_(runtime) {
  if (!base.empty()) {
    LoadOptions load;
    for (const auto& [k, v] : base_args.items()) load.args[k] = v;
    LoadResult r = load_graph_file(base, load);
    if (r.ok()) base_ = std::move(r.graph);
    else base_error_ = "base behaviour: " + describe(r.errors);
  }
  subscription_ = rt_.bus().subscribe({}, {}, [this](const Event& e) { on_event(e); });
}

SkillServer::SkillServer(Runtime& runtime, GraphSpec base) : rt_(runtime), base_(std::move(base)) {
  subscription_ = rt_.bus().subscribe({}, {}, [this](const Event& e) { on_event(e); });
}

SkillServer::~SkillServer() {
  if (settler_.joinable()) {
    settler_.request_stop();
    settle_cv_.notify_all();
    settler_.join();
  }
  rt_.bus().unsubscribe(subscription_);
}

void SkillServer::declare(SkillBinding binding) {
  std::string name = binding.name;
  bindings_[name] = std::move(binding);
}

const SkillBinding* SkillServer::find(const std::string& name) const {
  auto it = bindings_.find(name);
  return it == bindings_.end() ? nullptr : &it->second;
}

namespace {

// Adds one skill's behaviour to `into`. A node of the base that the behaviour configures
// differently (motion control with the skill's goal) is the skill's while it is active; a node
// two skills configure differently is a conflict. Returns the nodes the skill owns or shares with
// another skill: their events are the skill's.
bool merge(GraphSpec& into, std::map<std::string, std::string>& owner, const GraphSpec& part, const std::string& skill,
           std::vector<std::string>& nodes, std::string& message) {
  for (const auto& [id, decl] : part.nodes) {
    auto it = into.nodes.find(id);
    if (it == into.nodes.end()) {
      into.nodes.emplace(id, decl);
      owner[id] = skill;
      nodes.push_back(id);
      continue;
    }
    const bool same = it->second.type == decl.type && it->second.params == decl.params;
    const std::string& current = owner[id];
    if (current.empty()) {  // the base's
      if (same) continue;
      it->second = decl;
      owner[id] = skill;
      nodes.push_back(id);
    } else if (same) {
      nodes.push_back(id);
    } else {
      message = "skill " + skill + ": node \"" + id + "\" is configured differently by the active skill " + current +
                " (" + it->second.params.dump() + " vs " + decl.params.dump() + "); one owner at a time";
      return false;
    }
  }
  for (const auto& e : part.edges) {
    bool have = std::any_of(into.edges.begin(), into.edges.end(), [&](const EdgeDecl& x) {
      return x.from.str() == e.from.str() && x.to.str() == e.to.str();
    });
    if (!have) into.edges.push_back(e);
  }
  // A base node the behaviour wires to is one whose events it hears: `say` feeds the base's
  // hw.speech and ends on its speech.said. (Nodes another skill owns stay that skill's.)
  for (const auto& e : part.edges)
    for (const std::string* id : {&e.from.node, &e.to.node}) {
      auto o = owner.find(*id);
      if ((o != owner.end() && !o->second.empty()) || !into.nodes.count(*id)) continue;
      if (std::find(nodes.begin(), nodes.end(), *id) == nodes.end()) nodes.push_back(*id);
    }
  return true;
}

}  // namespace

std::shared_ptr<const GraphSpec> SkillServer::compose(std::vector<Activation>& set, std::string& message) const {
  if (!base_error_.empty()) {
    message = base_error_;
    return nullptr;
  }
  auto graph = std::make_shared<GraphSpec>(base_);
  std::map<std::string, std::string> owner;  // node id → owning skill ("" = the base)
  for (auto& a : set) {
    LoadOptions load;
    for (const auto& [k, v] : a.args.items()) load.args[k] = v;
    LoadResult r = load_graph_file(a.binding->behaviour, load);
    if (!r.ok()) {
      message = "skill " + a.binding->name + ": " + describe(r.errors);
      return nullptr;
    }
    a.nodes.clear();
    if (!merge(*graph, owner, r.graph, a.binding->name, a.nodes, message)) return nullptr;
    if (graph->name.empty()) graph->name = r.graph.name;
  }
  return graph;
}

SkillResult SkillServer::apply(std::vector<Activation> next) {
  SkillResult result;
  std::shared_ptr<const GraphSpec> graph = compose(next, result.message);
  if (!graph) return result;
  Edit e;
  e.op = Edit::Op::apply;
  e.spec = graph;
  result.tx = rt_.transact({e});
  if (!result.tx.ok) {
    result.message = result.tx.message();
    return result;
  }
  result.ok = true;
  std::lock_guard lock(mu_);
  // An end that on_event recorded while the transaction ran is in active_, not in `next` (a copy
  // taken before it): keep it, or that skill would never settle.
  for (auto& a : next)
    for (const auto& now : active_)
      if (now.id == a.id && now.ended) a.ended = true;
  active_ = std::move(next);
  return result;
}

SkillResult SkillServer::activate(const std::string& skill, const json& args) {
  SkillResult bad;
  const SkillBinding* b = find(skill);
  if (!b) {
    bad.message = "no skill \"" + skill + "\" is declared";
    return bad;
  }
  Activation a;
  a.binding = b;
  a.args = json::object();
  if (args.is_array()) {
    if (args.size() != b->args.size()) {
      bad.message = "skill " + skill + " takes " + std::to_string(b->args.size()) + " argument(s), got " +
                    std::to_string(args.size());
      return bad;
    }
    for (size_t i = 0; i < args.size(); ++i) a.args[b->args[i]] = args[i];
  } else if (args.is_object()) {
    for (const auto& [k, v] : args.items()) {
      if (std::find(b->args.begin(), b->args.end(), k) == b->args.end()) {
        bad.message = "skill " + skill + " has no argument \"" + k + "\"";
        return bad;
      }
      a.args[k] = v;
    }
  } else if (!args.is_null()) {
    bad.message = "skill arguments must be an array or an object";
    return bad;
  }
  std::lock_guard change(change_mu_);
  std::vector<Activation> next;
  {
    std::lock_guard lock(mu_);
    next = active_;
    a.id = next_id_;
  }
  next.push_back(a);
  SkillResult r = apply(std::move(next));
  if (r.ok) {
    r.activation = a.id;
    ++next_id_;
  }
  return r;
}

SkillResult SkillServer::deactivate(uint64_t activation) {
  std::lock_guard change(change_mu_);
  std::vector<Activation> next;
  {
    std::lock_guard lock(mu_);
    next = active_;
  }
  auto it = std::find_if(next.begin(), next.end(), [&](const Activation& a) { return a.id == activation; });
  if (it == next.end()) {
    SkillResult bad;
    bad.message = "activation " + std::to_string(activation) + " is not active";
    return bad;
  }
  next.erase(it);
  return apply(std::move(next));
}

SkillResult SkillServer::settle() {
  std::lock_guard change(change_mu_);
  std::vector<Activation> next;
  {
    std::lock_guard lock(mu_);
    next = active_;
  }
  size_t before = next.size();
  std::erase_if(next, [](const Activation& a) { return a.ended; });
  if (next.size() == before) {
    SkillResult nothing;
    nothing.ok = true;
    return nothing;
  }
  return apply(std::move(next));
}

SkillResult SkillServer::deactivate_all() {
  std::lock_guard change(change_mu_);
  return apply({});
}

std::vector<uint64_t> SkillServer::active() const {
  std::lock_guard lock(mu_);
  std::vector<uint64_t> ids;
  for (const auto& a : active_)
    if (!a.ended) ids.push_back(a.id);
  return ids;
}

std::vector<SkillEvent> SkillServer::take_events() {
  std::lock_guard lock(mu_);
  return std::exchange(events_, {});
}

void SkillServer::on_event(const Event& e) {
  if (e.node == kNode) return;  // our own announcements
  std::vector<SkillEvent> fresh;
  bool ended = false;
  {
    std::lock_guard lock(mu_);
    for (auto& a : active_) {
      if (a.ended || std::find(a.nodes.begin(), a.nodes.end(), e.node) == a.nodes.end()) continue;
      for (const auto& rule : a.binding->events) {
        if (!glob_match(rule.on, e.name)) continue;
        SkillEvent s;
        s.activation = a.id;
        s.skill = a.binding->name;
        s.name = rule.emit.empty() ? e.name : rule.emit;
        s.node = e.node;
        s.payload = e.payload;
        s.stamp = e.stamp;
        if (rule.then != EventRule::Then::keep) {
          a.ended = ended = true;
          s.end = rule.then == EventRule::Then::succeed ? SkillEvent::End::succeeded : SkillEvent::End::failed;
        }
        fresh.push_back(s);
        events_.push_back(std::move(s));
        break;
      }
    }
  }
  if (ended) {
    { std::lock_guard g(settle_mu_); }  // a settler between its check and its wait must not miss this
    settle_cv_.notify_all();
  }
  // Announced on the bus too (node "skills"), for control-socket subscribers and recorders;
  // outside the lock, since the bus calls its handlers, this one included, on this thread.
  for (const auto& s : fresh) {
    Event out;
    out.name = s.name;
    out.node = kNode;
    out.seq = e.seq;
    out.epoch = e.epoch;
    out.stamp = s.stamp;
    out.payload = {{"skill", s.skill}, {"activation", s.activation}, {"from", s.node}, {"payload", s.payload}};
    if (s.end != SkillEvent::End::none)
      out.payload["end"] = s.end == SkillEvent::End::succeeded ? "succeeded" : "failed";
    rt_.bus().publish(out);
  }
}

void SkillServer::start_settler() {
  settler_ = std::jthread([this](std::stop_token stop) {
    std::unique_lock lock(settle_mu_);
    while (!stop.stop_requested()) {
      settle_cv_.wait(lock, stop, [this] {
        std::lock_guard g(mu_);
        return std::any_of(active_.begin(), active_.end(), [](const Activation& a) { return a.ended; });
      });
      if (stop.stop_requested()) break;
      lock.unlock();
      SkillResult r = settle();
      lock.lock();
      if (!r.ok) break;  // cannot happen unless the base graph broke; the next activation reports it
    }
  });
}

}  // namespace fovea::skills
