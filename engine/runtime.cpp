// The runtime (DESIGN §5). A wave is one packet of one source and every node that packet
// triggers. Each node of a wave waits for its trigger predecessors and for its own previous wave
// (a per-node FIFO of tickets), so waves overlap while every node — and so every sink — sees them
// in order. Ready nodes run on a oneTBB arena; a node with one ready successor runs it inline.
// Transactions (runtime_tx.cpp) swap the generation between two waves; see runtime_impl.hpp for
// the locks.
#include "engine/runtime.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

#include "engine/runtime_impl.hpp"
#include "engine/tsan.hpp"

namespace fovea {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
constexpr double kDeterministicDefaultPeriod = 1.0 / 30;  // virtual spacing of rate-less sources
}  // namespace

// ---- set-up -----------------------------------------------------------------------------------

void Runtime::Impl::build() {
  if (opt.clock) clock = opt.clock;
  else if (opt.deterministic) own_clock = std::make_unique<ManualClock>(), clock = own_clock.get();
  else own_clock = std::make_unique<SteadyClock>(), clock = own_clock.get();
  epoch = opt.epoch;
  plan = make_plan(graph, registry);
  if (!opt.clock && !opt.deterministic) {
    steady = true;
    steady_offset = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count() - clock->now();
  }
  int threads = opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, threads);
  // No slot is reserved for callers: source threads only hand waves in, workers run them. TBB's
  // default caps workers at cores - 1, so raise the cap to what this runtime asks for.
  parallelism = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      static_cast<size_t>(threads) + 1);
  arena = std::make_unique<tbb::task_arena>(threads, 0);
  max_in_flight = opt.deterministic ? 1 : (opt.max_in_flight > 0 ? opt.max_in_flight : threads + 1);
  turn_cap = static_cast<size_t>(max_in_flight) + 1;
  state.resize(plan.nodes.size());
  for (const auto& pn : plan.nodes) {
    const NodeDecl& decl = graph.nodes.at(pn.id);
    auto node = registry.create(pn.spec->type);
    node->attach({pn.id, clock, &bus, decl.base_dir});
    try {
      node->configure(Params(decl.params));
    } catch (const std::exception& e) {
      throw ConfigError(pn.id + " (" + pn.spec->type + "): " + e.what());
    }
    nodes.push_back(std::move(node));
  }
  for (int i = 0; i < plan.latest_slots; ++i) latest.push_back(std::make_unique<LatestSlot>());
  install_generation();
}

const Origin* Runtime::Impl::intern_origins(const PlanNode& pn, const std::string& type) {
  // Packets keep a pointer to their producer's origin for as long as they live, which may be
  // longer than the node (a tracker holding an old frame): origins are never freed.
  auto& slot = origin_store[pn.id + '\n' + type];
  if (!slot) {
    slot = std::make_unique<Origin[]>(std::max<size_t>(1, pn.spec->outputs.size()));
    for (size_t k = 0; k < pn.spec->outputs.size(); ++k) slot[k] = {pn.id, pn.spec->outputs[k].name};
  }
  return slot.get();
}

void Runtime::Impl::install_generation() {
  origins.assign(plan.nodes.size(), nullptr);
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    const PlanNode& pn = plan.nodes[i];
    if (!state[i]) {
      auto st = std::make_unique<NodeState>();
      st->ring = std::make_unique<NodeState::TurnSlot[]>(turn_cap);
      st->ring[0].arrivals.store(1);  // wave 0 has no predecessor here
      st->state = Lifecycle::configured;
      for (size_t k = 0; k < pn.spec->inputs.size(); ++k)
        if (pn.spec->inputs[k].deadline > 0) {
          DeadlineState d;
          d.input = static_cast<int>(k);
          d.seconds = pn.spec->inputs[k].deadline;
          st->deadlines.push_back(std::move(d));
        }
      state[i] = std::move(st);
    }
    state[i]->feeds_latest = false;
    for (const auto& slots : pn.latest_out) state[i]->feeds_latest = state[i]->feeds_latest || !slots.empty();
    origins[i] = intern_origins(pn, pn.spec->type);
  }
}

void Runtime::Impl::activate_node(size_t i) {
  nodes[i]->activate();
  state[i]->state = Lifecycle::active;
  arm_deadlines(i, clock->now());
}

void Runtime::Impl::activate_all() {
  std::shared_lock g(gen_mu);
  for (size_t i = 0; i < nodes.size(); ++i)
    if (state[i]->state == Lifecycle::configured) activate_node(i);
}

void Runtime::Impl::deactivate_all() {
  std::shared_lock g(gen_mu);
  for (size_t i = nodes.size(); i-- > 0;) {
    Lifecycle s = state[i]->state;
    if (s != Lifecycle::active && s != Lifecycle::error) continue;
    try {
      nodes[i]->deactivate();
    } catch (const std::exception& e) {
      spdlog::warn("{}: deactivate failed: {}", plan.nodes[i].id, e.what());
    }
    state[i]->state = Lifecycle::inactive;
  }
}

// ---- running one node of one wave --------------------------------------------------------------

void Runtime::Impl::gather_inputs(const PlanNode& pn, const Wave& w, std::span<Packet> in) {
  for (size_t k = 0; k < pn.inputs.size(); ++k) {
    const InputBinding& b = pn.inputs[k];
    if (b.latest_slot >= 0) {
      std::lock_guard lock(latest[static_cast<size_t>(b.latest_slot)]->mu);
      in[k] = latest[static_cast<size_t>(b.latest_slot)]->packet;
    } else if (int from = b.from_node >= 0 ? w.plan->local_of[static_cast<size_t>(b.from_node)] : -1; from >= 0) {
      in[k] = w.outputs[w.plan->out_offset[static_cast<size_t>(from)] + static_cast<size_t>(b.from_port)];
    } else {  // unconnected, or fed by another source's waves
      in[k] = Packet();
    }
  }
}

void Runtime::Impl::publish_latest(Wave* w, int node, std::span<const Packet> outs) {
  const PlanNode& pn = plan.nodes[static_cast<size_t>(node)];
  for (size_t port = 0; port < outs.size(); ++port) {
    if (!outs[port]) continue;
    for (int slot : pn.latest_out[port]) {
      if (opt.deterministic && w) {
        std::lock_guard lock(w->deferred_mu);
        w->deferred_latest.emplace_back(slot, outs[port]);
      } else {
        std::lock_guard lock(latest[static_cast<size_t>(slot)]->mu);
        latest[static_cast<size_t>(slot)]->packet = outs[port];
      }
    }
  }
}

void Runtime::Impl::error_event(std::vector<Event>& events, const std::string& node, const WaveMeta& m,
                                const std::string& what) {
  Event e;
  e.name = "node.error";
  e.node = node;
  e.seq = m.seq;
  e.epoch = m.epoch;
  e.stamp = m.stamp;
  e.payload = {{"node", node}, {"wave", m.seq}, {"source", m.source}, {"message", what}};
  events.push_back(std::move(e));
}

void Runtime::Impl::call_node(int node, Context& ctx, std::span<Packet> in) {
  NodeState& st = *state[static_cast<size_t>(node)];
  // Isolated: a node that runs parallel work of its own (OpenCV on TBB, a plugin) must not pick
  // up another node's task while it waits, which would break per-node ordering and re-enter this
  // thread's input buffer.
  if (st.deadlines.empty()) {
    tbb::this_task_arena::isolate([&] { nodes[static_cast<size_t>(node)]->process(ctx); });
    return;
  }
  // An actuator: never at the same time as its safe action; commands withheld while estopped.
  std::lock_guard lock(st.act_mu);
  if (estopped.load()) {
    for (const auto& d : st.deadlines) in[static_cast<size_t>(d.input)] = Packet();
  } else {
    note_fresh(static_cast<size_t>(node), in, ctx.now());
  }
  tbb::this_task_arena::isolate([&] { nodes[static_cast<size_t>(node)]->process(ctx); });
}

void Runtime::Impl::run_local(Wave* w, int local) {
  const SourcePlan& sp = *w->plan;
  int node = sp.nodes[static_cast<size_t>(local)];
  const PlanNode& pn = plan.nodes[static_cast<size_t>(node)];
  NodeState& st = *state[static_cast<size_t>(node)];
  // Inputs on the stack for the usual few ports (a thread_local vector costs two TLS look-ups
  // per call in a shared library).
  constexpr size_t kInline = 8;
  Packet inline_in[kInline];
  std::vector<Packet> heap_in;
  std::span<Packet> in;
  if (pn.inputs.size() <= kInline) {
    in = std::span<Packet>(inline_in, pn.inputs.size());
  } else {
    heap_in.resize(pn.inputs.size());
    in = heap_in;
  }
  gather_inputs(pn, *w, in);
  bool any = false, missing = false;
  for (size_t k = 0; k < pn.inputs.size(); ++k) {
    if (pn.inputs[k].mode != InputMode::trigger || pn.inputs[k].from_node < 0) continue;
    any = any || static_cast<bool>(in[k]);
    missing = missing || (!in[k] && !pn.inputs[k].optional);
  }
  Lifecycle life = st.state.load(std::memory_order_relaxed);
  bool runnable = life == Lifecycle::active || life == Lifecycle::error;
  std::span<Packet> outs(w->outputs.data() + sp.out_offset[static_cast<size_t>(local)], pn.spec->outputs.size());
  if (any && !missing && runnable) {
    auto t0 = std::chrono::steady_clock::now();
    double now = steady ? std::chrono::duration<double>(t0.time_since_epoch()).count() - steady_offset : clock->now();
    Context ctx(*pn.spec, in, outs, w->meta, &w->events[static_cast<size_t>(local)], now, origins[static_cast<size_t>(node)]);
    try {
      call_node(node, ctx, in);
    } catch (const std::exception& e) {
      for (auto& o : outs) o = Packet();
      st.errors.fetch_add(1, std::memory_order_relaxed);
      st.state = Lifecycle::error;
      {
        std::lock_guard lock(error_mu);
        st.last_error = e.what();
      }
      error_event(w->events[static_cast<size_t>(local)], pn.id, *w->meta, e.what());
    }
    st.hist.record(seconds_since(t0));
    // One process() of a node at a time (its FIFO turn): a single writer needs no RMW.
    st.calls.store(st.calls.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    for (auto& e : w->events[static_cast<size_t>(local)]) e.node = pn.id;
    if (st.feeds_latest) publish_latest(w, node, outs);
  } else {
    st.skips.store(st.skips.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
}

// The arrival that completes a slot's pair gives that wave its turn at the node.
void Runtime::Impl::arrive(NodeState& st, int64_t index, int node, std::vector<std::pair<Wave*, int>>& ready) {
  auto& slot = st.ring[static_cast<size_t>(index) % turn_cap];
  if (slot.arrivals.fetch_add(1, std::memory_order_acq_rel) != 1) return;
  slot.arrivals.store(0, std::memory_order_relaxed);
  Wave* next = slot.wave.load(std::memory_order_acquire);
  int local = next->plan->local_of[static_cast<size_t>(node)];
  if (next->pending[static_cast<size_t>(local)].fetch_sub(1, std::memory_order_acq_rel) == 1) ready.emplace_back(next, local);
}

// Gives the node's turn to its next wave.
void Runtime::Impl::pass_turn(int node, Wave* w, int local, std::vector<std::pair<Wave*, int>>& ready) {
  arrive(*state[static_cast<size_t>(node)], w->turn[static_cast<size_t>(local)] + 1, node, ready);
}

void Runtime::Impl::execute(Wave* w, int local) {
  std::vector<std::pair<Wave*, int>> ready;
  ready.emplace_back(w, local);
  while (!ready.empty()) {
    auto [wave, l] = ready.back();
    ready.pop_back();
    run_local(wave, l);
    finish_local(wave, l, ready);
    // Run one ready node inline; hand the rest to the arena (parallel branches).
    while (ready.size() > 1) {
      auto [w2, l2] = ready.back();
      ready.pop_back();
      spawn(w2, [this, w2 = w2, l2 = l2] { execute(w2, l2); });
    }
  }
}

void Runtime::Impl::finish_local(Wave* w, int local, std::vector<std::pair<Wave*, int>>& ready) {
  const SourcePlan& sp = *w->plan;
  int node = sp.nodes[static_cast<size_t>(local)];
  for (int succ : sp.succ[static_cast<size_t>(local)])
    if (w->pending[static_cast<size_t>(succ)].fetch_sub(1, std::memory_order_acq_rel) == 1) ready.emplace_back(w, succ);
  if (local != 0) pass_turn(node, w, local, ready);
  if (w->remaining.fetch_sub(1, std::memory_order_acq_rel) == 1) complete(w);
}

// ---- waves --------------------------------------------------------------------------------------

std::unique_ptr<Wave> Runtime::Impl::new_wave(int source, MetaPtr meta) {
  auto w = std::make_unique<Wave>();
  w->source = source;
  w->meta = std::move(meta);
  w->plan = &plan.sources.at(static_cast<size_t>(plan.nodes[static_cast<size_t>(source)].source_index));
  w->outputs.resize(w->plan->out_total);
  w->events.resize(w->plan->nodes.size());
  return w;
}

// Registers the wave with every node it includes, then starts it. The source (local 0) already
// ran: its outputs are in the wave.
void Runtime::Impl::admit(std::unique_ptr<Wave> owned_wave) {
  Wave* w = owned_wave.get();
  const SourcePlan& sp = *w->plan;
  size_t n = sp.nodes.size();
  w->pending = std::make_unique<std::atomic<int>[]>(n);
  w->turn = std::make_unique<int64_t[]>(n);
  for (size_t l = 1; l < n; ++l) w->pending[l].store(sp.npred[l] + 1, std::memory_order_relaxed);
  w->remaining.store(static_cast<int>(n), std::memory_order_relaxed);
  std::vector<std::pair<Wave*, int>> ready;
  {
    std::lock_guard lock(admit_mu);
    w->ticket = next_ticket++;
    {
      std::lock_guard dl(done_mu);
      owned.emplace(w->ticket, owned_wave.release());
    }
    for (size_t l = 1; l < n; ++l) {
      NodeState& st = *state[static_cast<size_t>(sp.nodes[l])];
      int64_t index = st.admitted++;
      w->turn[l] = index;
      st.ring[static_cast<size_t>(index) % turn_cap].wave.store(w, std::memory_order_release);
      arrive(st, index, sp.nodes[l], ready);
    }
  }
  in_arena([&] {
    spawn(w, [this, w] {
      std::vector<std::pair<Wave*, int>> r;
      finish_local(w, 0, r);
      for (auto& [wave, l] : r) spawn(wave, [this, wave = wave, l = l] { execute(wave, l); });
    });
    for (auto& [wave, l] : ready) spawn(wave, [this, wave = wave, l = l] { execute(wave, l); });
  });
}

void Runtime::Impl::complete(Wave* w) {
  std::vector<std::unique_ptr<Wave>> publish;
  {
    std::lock_guard lock(done_mu);
    auto it = owned.find(w->ticket);
    finished.emplace(w->ticket, std::unique_ptr<Wave>(it->second));
    owned.erase(it);
    while (!finished.empty() && finished.begin()->first == next_to_publish) {
      publish.push_back(std::move(finished.begin()->second));
      finished.erase(finished.begin());
      ++next_to_publish;
    }
    // Publishing under done_mu keeps events in wave order across threads.
    for (auto& pw : publish) {
      for (auto& [slot, p] : pw->deferred_latest) {
        std::lock_guard sl(latest[static_cast<size_t>(slot)]->mu);
        latest[static_cast<size_t>(slot)]->packet = p;
      }
      for (const auto& evs : pw->events)
        for (const auto& e : evs) bus.publish(e);
      completed.fetch_add(1, std::memory_order_relaxed);
      if (on_wave) on_wave(*pw->meta);
    }
  }
  std::vector<std::unique_ptr<Wave>> next_live;
  {
    std::lock_guard lock(flow_mu);
    // A wave leaves flight when it is published, i.e. in order: a finished wave waiting for an
    // earlier one still holds its slot.
    in_flight -= static_cast<int>(publish.size());
    while (!live_pending.empty() && in_flight < max_in_flight) {
      next_live.push_back(std::move(live_pending.front()));
      live_pending.pop_front();
      ++in_flight;
    }
  }
  notify_flow();
  for (auto& lw : next_live) admit(std::move(lw));
  pump();
}

bool Runtime::Impl::idle_locked() const {
  if (in_flight != 0 || !live_pending.empty()) return false;
  for (const auto& p : pulled)
    if (p.capturing) return false;
  return true;
}

void Runtime::Impl::notify_flow() { flow_cv.notify_all(); }

// Starts a capture for every pulled source that is free while slots are free.
void Runtime::Impl::pump() {
  for (;;) {
    PulledSource* src = nullptr;
    {
      std::lock_guard lock(flow_mu);
      if (pulled.empty() || in_flight >= max_in_flight || !gate_open_locked()) return;
      for (auto& p : pulled) {
        if (stopping.load()) p.done = true;
        if (!p.done && !p.capturing && state[static_cast<size_t>(p.node)]->state.load() == Lifecycle::active) {
          src = &p;
          break;
        }
      }
      if (!src) return;
      src->capturing = true;
      take_step_locked();
      ++in_flight;
    }
    in_arena([this, src] { spawn(src, [this, src] { capture_pulled(*src); }); });
  }
}

void Runtime::Impl::capture_pulled(PulledSource& src) {
  bool eos = false;
  auto w = capture(src.node, src.seq, clock->now(), eos);
  bool produced = w != nullptr;
  // Admit before releasing the source: its next capture must get a later ticket.
  if (produced) admit(std::move(w));
  {
    std::lock_guard lock(flow_mu);
    ++src.seq;
    src.capturing = false;
    if (eos || (opt.max_frames > 0 && src.seq >= opt.max_frames) || stopping.load()) src.done = true;
    if (!produced) --in_flight;
  }
  notify_flow();
  pump();
}

// ---- sources ------------------------------------------------------------------------------------

MetaPtr Runtime::Impl::wave_meta(int node, int64_t seq, double stamp) {
  auto m = std::make_shared<WaveMeta>();
  m->source = plan.nodes[static_cast<size_t>(node)].id;
  m->seq = seq;
  m->stamp = stamp;
  m->epoch = epoch.load(std::memory_order_relaxed);
  return m;
}

// Runs a source's process(); returns the wave, or null when it produced nothing. Sets eos.
std::unique_ptr<Wave> Runtime::Impl::capture(int node, int64_t seq, double stamp, bool& eos) {
  const PlanNode& pn = plan.nodes[static_cast<size_t>(node)];
  NodeState& st = *state[static_cast<size_t>(node)];
  auto w = new_wave(node, wave_meta(node, seq, stamp));
  std::vector<Packet> in(pn.inputs.size());
  gather_inputs(pn, *w, in);
  std::span<Packet> outs(w->outputs.data(), pn.spec->outputs.size());
  Context ctx(*pn.spec, in, outs, w->meta, &w->events[0], clock->now(), origins[static_cast<size_t>(node)]);
  auto t0 = std::chrono::steady_clock::now();
  bool failed = false;
  try {
    call_node(node, ctx, in);
  } catch (const std::exception& e) {
    failed = true;
    for (auto& o : outs) o = Packet();
    st.errors.fetch_add(1, std::memory_order_relaxed);
    st.state = Lifecycle::error;
    {
      std::lock_guard lock(error_mu);
      st.last_error = e.what();
    }
    error_event(w->events[0], pn.id, *w->meta, e.what());
  }
  st.hist.record(seconds_since(t0));
  st.calls.fetch_add(1, std::memory_order_relaxed);
  eos = ctx.eos();
  w->meta = ctx.meta();  // a camera source may have stamped the capture pose
  for (auto& e : w->events[0]) e.node = pn.id;
  if (failed) {
    for (const auto& e : w->events[0]) bus.publish(e);
    return nullptr;
  }
  bool any = std::any_of(outs.begin(), outs.end(), [](const Packet& p) { return static_cast<bool>(p); });
  if (!any) {
    for (const auto& e : w->events[0]) bus.publish(e);
    return nullptr;
  }
  // Packets made before set_pose carry the old meta; re-stamping is the source's business, so
  // the pose must be set before the first out() (Context::set_pose documents it).
  publish_latest(nullptr, node, outs);
  return w;
}

void Runtime::Impl::source_loop(SourceThread* t) {
  double t0 = clock->now();
  for (int64_t seq = 0;;) {
    if (t->stop.load() || stopping.load() || (opt.max_frames > 0 && seq >= opt.max_frames)) break;
    double period = t->node->period();
    if (period > 0 && !clock->sleep_until(t0 + static_cast<double>(seq) * period, t->stop)) break;
    std::shared_lock g(gen_mu);
    bool live = false;
    {
      std::unique_lock fl(flow_mu);
      auto pass = [&] {
        if (t->stop.load() || stopping.load() || holding) return true;
        live = plan.nodes[static_cast<size_t>(t->index)].spec->source == SourceKind::live;
        return state[static_cast<size_t>(t->index)]->state.load() == Lifecycle::active && gate_open_locked() &&
               (live || in_flight < max_in_flight);  // file sources wait for a slot: they never drop
      };
      flow_cv.wait(fl, pass);
      if (t->stop.load() || stopping.load()) break;
      if (holding) {  // a commit is draining: let it have the generation, then look again
        g.unlock();
        flow_cv.wait(fl, [&] { return !holding || t->stop.load() || stopping.load(); });
        continue;
      }
      take_step_locked();
      if (!live) ++in_flight;
    }
    if (period > 0 && clock->now() > t0 + static_cast<double>(seq + 1) * period)
      t0 = clock->now() - static_cast<double>(seq) * period;  // after a pause: no burst to catch up
    int node = t->index;
    bool eos = false;
    auto w = capture(node, seq, clock->now(), eos);
    ++seq;
    if (!w) {
      if (!live) {
        std::lock_guard lock(flow_mu);
        --in_flight;
      }
      notify_flow();
      if (eos) break;
      continue;
    }
    if (!live) {
      admit(std::move(w));
    } else {
      std::unique_ptr<Wave> dropped;
      bool now = false;
      {
        std::lock_guard lock(flow_mu);
        if (in_flight < max_in_flight) {
          ++in_flight;
          now = true;
        } else {
          live_pending.push_back(std::move(w));
          int queued = 0;
          for (const auto& pw : live_pending) queued += pw->source == node ? 1 : 0;
          if (queued > opt.live_queue) {  // drop this source's oldest waiting frame
            auto it = std::find_if(live_pending.begin(), live_pending.end(), [&](const auto& pw) { return pw->source == node; });
            dropped = std::move(*it);
            live_pending.erase(it);
            state[static_cast<size_t>(node)]->drops.fetch_add(1, std::memory_order_relaxed);
          }
        }
      }
      if (now) admit(std::move(w));
    }
    if (eos) break;
  }
  {
    std::lock_guard lock(flow_mu);
    t->done = true;
  }
  notify_flow();
}

// Sources of the current generation that nothing drives yet get a thread or a pulled entry.
// Caller holds gen_mu exclusively (or no other thread runs).
void Runtime::Impl::start_sources_locked() {
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    const auto& pn = plan.nodes[i];
    if (pn.spec->source == SourceKind::none) continue;
    if (pn.spec->source == SourceKind::file && nodes[i]->period() <= 0) {
      std::lock_guard lock(flow_mu);
      if (std::none_of(pulled.begin(), pulled.end(), [&](const PulledSource& p) { return p.id == pn.id; }))
        pulled.push_back({pn.id, static_cast<int>(i)});
      continue;
    }
    auto& t = source_threads[pn.id];
    if (t) continue;
    t = std::make_unique<SourceThread>();
    t->id = pn.id;
    t->node = nodes[i].get();
    t->index = static_cast<int>(i);
    t->thread = std::thread([this, p = t.get()] { source_loop(p); });
  }
}

void Runtime::Impl::run_threaded() {
  {
    std::unique_lock g(gen_mu);
    {
      std::lock_guard lock(flow_mu);
      threaded_running = true;
    }
    start_sources_locked();
  }
  pump();
  {
    std::unique_lock lock(flow_mu);
    flow_cv.wait(lock, [&] {
      if (stopping.load()) return true;
      if (opt.keep_alive || !idle_locked()) return false;
      for (const auto& p : pulled)
        if (!p.done) return false;
      for (const auto& [id, t] : source_threads)
        if (!t->done) return false;
      return true;
    });
    threaded_running = false;
  }
  std::vector<std::unique_ptr<SourceThread>> threads;
  {
    std::unique_lock g(gen_mu);
    for (auto& [id, t] : source_threads) {
      t->stop = true;
      threads.push_back(std::move(t));
    }
    source_threads.clear();
    std::lock_guard lock(flow_mu);
    for (auto& t : retired_threads) threads.push_back(std::move(t));
    retired_threads.clear();
  }
  notify_flow();
  clock->wake();
  for (auto& t : threads) t->thread.join();
  {
    std::unique_lock lock(flow_mu);
    flow_cv.wait(lock, [&] { return idle_locked(); });
  }
  in_arena([&] { tasks.wait(); });
  tsan_acquire(&tasks);
}

// One wave at a time, sources ordered by virtual stamp then id (DESIGN §5). A commit (from the
// on_boundary hook or another thread) changes the sources between two waves.
void Runtime::Impl::run_deterministic() {
  auto* manual = dynamic_cast<ManualClock*>(clock);
  det_origin = clock->now();
  for (;;) {
    if (stopping.load()) break;
    if (on_boundary) on_boundary(completed.load());
    std::shared_lock g(gen_mu);
    uint64_t gen_seen = 0;
    {
      std::unique_lock fl(flow_mu);
      flow_cv.wait(fl, [&] { return stopping.load() || holding || gate_open_locked(); });
      if (stopping.load()) break;
      if (holding) {
        g.unlock();
        flow_cv.wait(fl, [&] { return !holding || stopping.load(); });
        continue;
      }
      gen_seen = generation;
    }
    for (size_t i = 0; i < plan.nodes.size(); ++i)
      if (plan.nodes[i].spec->source != SourceKind::none && !det.contains(plan.nodes[i].id))
        det[plan.nodes[i].id] = {0, det_now, false};
    std::string next_id;
    int next = -1;
    for (auto& [id, s] : det) {
      int i = plan.index_of(id);
      if (s.done || i < 0 || state[static_cast<size_t>(i)]->state.load() != Lifecycle::active) continue;
      if (next < 0 || s.stamp < det[next_id].stamp) next = i, next_id = id;  // map order: ties go to the smaller id
    }
    if (next < 0) {
      if (!opt.keep_alive) break;
      g.unlock();
      std::unique_lock fl(flow_mu);
      flow_cv.wait(fl, [&] { return stopping.load() || generation != gen_seen; });
      continue;
    }
    DetSource& src = det[next_id];
    det_now = src.stamp;
    if (manual) manual->set(det_origin + src.stamp);
    check_deadlines(clock->now());
    bool eos = false;
    {
      std::lock_guard lock(flow_mu);
      take_step_locked();
      ++in_flight;
    }
    auto w = capture(next, src.seq, det_origin + src.stamp, eos);
    if (w) {
      admit(std::move(w));
      in_arena([&] { tasks.wait(); });
      tsan_acquire(&tasks);
    } else {
      std::lock_guard lock(flow_mu);
      --in_flight;
    }
    notify_flow();
    double period = nodes[static_cast<size_t>(next)]->period();
    ++src.seq;
    src.stamp += period > 0 ? period : kDeterministicDefaultPeriod;
    if (eos || (opt.max_frames > 0 && src.seq >= opt.max_frames)) src.done = true;
  }
}

void Runtime::Impl::run() {
  is_running = true;
  activate_all();
  start_watchdog();
  try {
    if (opt.deterministic) run_deterministic();
    else run_threaded();
  } catch (...) {
    stop_watchdog();
    deactivate_all();
    is_running = false;
    throw;
  }
  stop_watchdog();
  deactivate_all();
  is_running = false;
}

// ---- the public face ----------------------------------------------------------------------------

Runtime::Runtime(const Registry& registry, GraphSpec graph, RunOptions options)
    : impl_(std::make_unique<Impl>(registry, std::move(graph), options)) {
  impl_->build();
}

Runtime::~Runtime() {
  stop();
  wait();
  for (size_t i = 0; i < impl_->nodes.size(); ++i) {
    try {
      impl_->nodes[i]->finalize();
    } catch (...) {
    }
  }
}

void Runtime::run() { impl_->run(); }
void Runtime::start() {
  impl_->is_running = true;
  impl_->driver = std::thread([this] { impl_->run(); });
}
void Runtime::stop() {
  impl_->stopping = true;
  impl_->notify_flow();
  impl_->clock->wake();
  if (!impl_->opt.clock) impl_->clock->interrupt();  // a caller's clock is the caller's to wake
}
void Runtime::wait() {
  if (impl_->driver.joinable()) impl_->driver.join();
}
bool Runtime::running() const { return impl_->is_running; }
EventBus& Runtime::bus() { return impl_->bus; }
Clock& Runtime::clock() { return *impl_->clock; }
GraphSpec Runtime::graph() const {
  std::shared_lock g(impl_->gen_mu);
  return impl_->graph;
}
json Runtime::graph_json() const {
  std::shared_lock g(impl_->gen_mu);
  return impl_->graph.to_json();
}
uint64_t Runtime::epoch() const { return impl_->epoch.load(); }
int64_t Runtime::waves_completed() const { return impl_->completed.load(); }
void Runtime::on_wave(std::function<void(const WaveMeta&)> fn) { impl_->on_wave = std::move(fn); }
void Runtime::on_boundary(std::function<void(int64_t)> fn) { impl_->on_boundary = std::move(fn); }

int64_t Runtime::drops() const {
  std::shared_lock g(impl_->gen_mu);
  int64_t d = 0;
  for (const auto& s : impl_->state) d += s->drops.load();
  return d;
}

std::vector<NodeStats> Runtime::stats() const {
  std::shared_lock g(impl_->gen_mu);
  std::vector<NodeStats> out;
  for (size_t i = 0; i < impl_->plan.nodes.size(); ++i) {
    const auto& pn = impl_->plan.nodes[i];
    const auto& st = *impl_->state[i];
    NodeStats s;
    s.node = pn.id;
    s.type = pn.spec->type;
    s.state = to_string(st.state.load());
    s.calls = st.calls.load();
    s.skips = st.skips.load();
    s.errors = st.errors.load();
    s.drops = st.drops.load();
    s.mean_ms = st.hist.mean() * 1e3;
    s.p99_ms = st.hist.quantile(0.99) * 1e3;
    out.push_back(std::move(s));
  }
  return out;
}

void Runtime::reset_stats() {
  std::shared_lock g(impl_->gen_mu);
  for (auto& st : impl_->state) {
    st->hist.reset();
    st->calls = 0, st->skips = 0, st->errors = 0, st->drops = 0;
  }
}

void Runtime::pause() {
  std::lock_guard lock(impl_->flow_mu);
  impl_->paused = true;
  impl_->step_budget = 0;
}
void Runtime::resume() {
  {
    std::lock_guard lock(impl_->flow_mu);
    impl_->paused = false;
  }
  impl_->notify_flow();
  impl_->pump();
}
void Runtime::step(int waves) {
  {
    std::lock_guard lock(impl_->flow_mu);
    if (impl_->paused) impl_->step_budget += std::max(0, waves);
  }
  impl_->notify_flow();
  impl_->pump();
}
bool Runtime::paused() const {
  std::lock_guard lock(impl_->flow_mu);
  return impl_->paused;
}

TxResult Runtime::transact(const std::vector<Edit>& edits, const TxOptions& options) {
  return impl_->transact(edits, options);
}
std::optional<json> Runtime::describe(const std::string& node) const { return impl_->describe(node); }
std::optional<json> Runtime::param(const std::string& node, const std::string& name) const {
  std::shared_lock g(impl_->gen_mu);
  auto it = impl_->graph.nodes.find(node);
  if (it == impl_->graph.nodes.end() || !it->second.params.contains(name)) return std::nullopt;
  return it->second.params[name];
}
void Runtime::estop(const std::string& reason) { impl_->estop(reason); }
void Runtime::release_estop() { impl_->release_estop(); }
bool Runtime::estopped() const { return impl_->estopped.load(); }

}  // namespace fovea
