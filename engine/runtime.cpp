// The runtime (DESIGN §5). A wave is one packet of one source and every node that packet
// triggers. Each node of a wave waits for its trigger predecessors and for its own previous wave
// (a per-node FIFO of tickets), so waves overlap while every node — and so every sink — sees them
// in order. Ready nodes run on a oneTBB arena; a node with one ready successor runs it inline.
#include "engine/runtime.hpp"

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include "engine/plan.hpp"

namespace fovea {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
constexpr double kDeterministicDefaultPeriod = 1.0 / 30;  // virtual spacing of rate-less sources
}  // namespace

struct Wave {
  uint64_t ticket = 0;
  int source = -1;  // node index
  MetaPtr meta;
  const SourcePlan* plan = nullptr;
  std::vector<Packet> outputs;                  // flat: plan->out_offset[local] + port
  std::unique_ptr<std::atomic<int>[]> pending;  // per local node: trigger preds left + turn token
  std::unique_ptr<int64_t[]> turn;              // per local node: this wave's place in the node's order
  std::atomic<int> remaining{0};                // local nodes not yet finished
  std::vector<std::vector<Event>> events;       // per local node, published at completion
  std::vector<std::pair<int, Packet>> deferred_latest;  // deterministic mode: applied at completion
  std::mutex deferred_mu;
};

struct Runtime::Impl {
  const Registry& registry;
  GraphSpec graph;
  RunOptions opt;
  std::unique_ptr<Clock> own_clock;
  Clock* clock = nullptr;
  EventBus bus;
  GraphPlan plan;
  std::vector<std::unique_ptr<Node>> nodes;
  // With the runtime's own SteadyClock, ctx.now() is derived from the timing read of the same
  // call: steady seconds minus this offset (one clock read per node call instead of two).
  bool steady = false;
  double steady_offset = 0;

  struct NodeState {
    // The node's order of waves without a lock: wave number i of this node takes slot i % cap;
    // its turn comes with the second of two arrivals (its admission, the end of wave i - 1 here).
    // cap >= waves in flight, so a slot is free again before it is reused.
    struct TurnSlot {
      std::atomic<Wave*> wave{nullptr};
      std::atomic<int> arrivals{0};
    };
    std::unique_ptr<TurnSlot[]> ring;
    int64_t admitted = 0;  // under admit_mu
    bool feeds_latest = false;
    DurationHistogram hist;
    std::atomic<int64_t> calls{0}, skips{0}, errors{0}, drops{0};
    std::atomic<Lifecycle> state{Lifecycle::created};
  };
  std::vector<std::unique_ptr<NodeState>> state;
  size_t turn_cap = 2;
  struct LatestSlot {
    std::mutex mu;
    Packet packet;
  };
  std::vector<std::unique_ptr<LatestSlot>> latest;

  std::unique_ptr<tbb::global_control> parallelism;  // lets the arena have `threads` workers
  std::unique_ptr<tbb::task_arena> arena;
  tbb::task_group tasks;

  // Admission: bounded waves in flight, live frames waiting for a slot.
  std::mutex flow_mu;
  std::condition_variable flow_cv;
  int in_flight = 0;
  int max_in_flight = 1;
  std::deque<std::unique_ptr<Wave>> live_pending;
  std::mutex admit_mu;
  uint64_t next_ticket = 0;

  // Completion in ticket order: events and callbacks are published in wave order.
  std::mutex done_mu;
  std::map<uint64_t, std::unique_ptr<Wave>> finished;
  std::map<uint64_t, Wave*> owned;  // admitted, not yet finished
  uint64_t next_to_publish = 0;
  std::atomic<int64_t> completed{0};
  std::function<void(const WaveMeta&)> on_wave;

  // File sources without a period are pulled: a worker captures their next wave as soon as a
  // slot is free (no source thread, no hand-over between threads per wave).
  struct PulledSource {
    int node = -1;
    int64_t seq = 0;
    bool capturing = false;
    bool done = false;
  };
  std::vector<PulledSource> pulled;  // guarded by flow_mu
  bool pulling = false;
  int waiting_threads = 0;           // source threads that may wait on flow_cv

  std::atomic<bool> stopping{false};
  std::atomic<bool> is_running{false};
  std::vector<std::thread> source_threads;
  std::thread driver;

  Impl(const Registry& r, GraphSpec g, RunOptions o) : registry(r), graph(std::move(g)), opt(o) {}

  // ---- set-up ---------------------------------------------------------------------------------

  void build() {
    if (opt.clock) clock = opt.clock;
    else if (opt.deterministic) own_clock = std::make_unique<ManualClock>(), clock = own_clock.get();
    else own_clock = std::make_unique<SteadyClock>(), clock = own_clock.get();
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
    for (size_t i = 0; i < plan.nodes.size(); ++i) {
      auto st = std::make_unique<NodeState>();
      st->ring = std::make_unique<NodeState::TurnSlot[]>(turn_cap);
      st->ring[0].arrivals.store(1);  // wave 0 has no predecessor here
      for (const auto& slots : plan.nodes[i].latest_out) st->feeds_latest = st->feeds_latest || !slots.empty();
      state.push_back(std::move(st));
    }
    for (int i = 0; i < plan.latest_slots; ++i) latest.push_back(std::make_unique<LatestSlot>());
    for (const auto& pn : plan.nodes) {
      const NodeDecl& decl = graph.nodes.at(pn.id);
      auto node = registry.create(pn.spec->type);
      node->attach({pn.id, clock, &bus, decl.base_dir});
      try {
        node->configure(Params(decl.params));
      } catch (const std::exception& e) {
        throw ConfigError(pn.id + " (" + pn.spec->type + "): " + e.what());
      }
      state[nodes.size()]->state = Lifecycle::configured;
      nodes.push_back(std::move(node));
    }
  }

  void activate_all() {
    for (size_t i = 0; i < nodes.size(); ++i) {
      nodes[i]->activate();
      state[i]->state = Lifecycle::active;
    }
  }

  void deactivate_all() {
    for (size_t i = nodes.size(); i-- > 0;) {
      if (state[i]->state != Lifecycle::active) continue;
      try {
        nodes[i]->deactivate();
      } catch (...) {
      }
      state[i]->state = Lifecycle::inactive;
    }
  }

  // ---- running one node of one wave ----------------------------------------------------------

  void gather_inputs(const PlanNode& pn, const Wave& w, std::span<Packet> in) {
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

  void publish_latest(Wave* w, int node, std::span<const Packet> outs) {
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

  void error_event(std::vector<Event>& events, const std::string& node, const WaveMeta& m, const std::string& what) {
    Event e;
    e.name = "node.error";
    e.node = node;
    e.seq = m.seq;
    e.epoch = m.epoch;
    e.stamp = m.stamp;
    e.payload = {{"node", node}, {"wave", m.seq}, {"source", m.source}, {"message", what}};
    events.push_back(std::move(e));
  }

  void run_local(Wave* w, int local) {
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
    std::span<Packet> outs(w->outputs.data() + sp.out_offset[static_cast<size_t>(local)], pn.spec->outputs.size());
    if (any && !missing) {
      auto t0 = std::chrono::steady_clock::now();
      double now = steady ? std::chrono::duration<double>(t0.time_since_epoch()).count() - steady_offset : clock->now();
      Context ctx(*pn.spec, in, outs, w->meta, &w->events[static_cast<size_t>(local)], now, pn.origins.data());
      try {
        // Isolated: a node that runs parallel work of its own (OpenCV on TBB, a plugin) must not
        // pick up another node's task while it waits, which would break per-node ordering and
        // re-enter this thread's input buffer.
        tbb::this_task_arena::isolate([&] { nodes[static_cast<size_t>(node)]->process(ctx); });
      } catch (const std::exception& e) {
        for (auto& o : outs) o = Packet();
        st.errors.fetch_add(1, std::memory_order_relaxed);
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
  void arrive(NodeState& st, int64_t index, int node, std::vector<std::pair<Wave*, int>>& ready) {
    auto& slot = st.ring[static_cast<size_t>(index) % turn_cap];
    if (slot.arrivals.fetch_add(1, std::memory_order_acq_rel) != 1) return;
    slot.arrivals.store(0, std::memory_order_relaxed);
    Wave* next = slot.wave.load(std::memory_order_acquire);
    int local = next->plan->local_of[static_cast<size_t>(node)];
    if (next->pending[static_cast<size_t>(local)].fetch_sub(1, std::memory_order_acq_rel) == 1) ready.emplace_back(next, local);
  }

  // Gives the node's turn to its next wave.
  void pass_turn(int node, Wave* w, int local, std::vector<std::pair<Wave*, int>>& ready) {
    arrive(*state[static_cast<size_t>(node)], w->turn[static_cast<size_t>(local)] + 1, node, ready);
  }

  void execute(Wave* w, int local) {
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
        tasks.run([this, w2 = w2, l2 = l2] { execute(w2, l2); });
      }
    }
  }

  void finish_local(Wave* w, int local, std::vector<std::pair<Wave*, int>>& ready) {
    const SourcePlan& sp = *w->plan;
    int node = sp.nodes[static_cast<size_t>(local)];
    for (int succ : sp.succ[static_cast<size_t>(local)])
      if (w->pending[static_cast<size_t>(succ)].fetch_sub(1, std::memory_order_acq_rel) == 1) ready.emplace_back(w, succ);
    if (local != 0) pass_turn(node, w, local, ready);
    if (w->remaining.fetch_sub(1, std::memory_order_acq_rel) == 1) complete(w);
  }

  // ---- waves ------------------------------------------------------------------------------------

  std::unique_ptr<Wave> new_wave(int source, MetaPtr meta) {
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
  void admit(std::unique_ptr<Wave> owned_wave) {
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
    arena->execute([&] {
      tasks.run([this, w] {
        std::vector<std::pair<Wave*, int>> r;
        finish_local(w, 0, r);
        for (auto& [wave, l] : r) tasks.run([this, wave = wave, l = l] { execute(wave, l); });
      });
      for (auto& [wave, l] : ready) tasks.run([this, wave = wave, l = l] { execute(wave, l); });
    });
  }

  void complete(Wave* w) {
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
    if (pulling) pump();
  }

  bool idle_locked() const {
    if (in_flight != 0 || !live_pending.empty()) return false;
    for (const auto& p : pulled)
      if (!p.done || p.capturing) return false;
    return true;
  }
  void notify_flow() {
    bool wake;
    {
      std::lock_guard lock(flow_mu);
      wake = waiting_threads > 0 || idle_locked() || stopping.load();
    }
    if (wake) flow_cv.notify_all();
  }

  // Starts a capture for every pulled source that is free while slots are free.
  void pump() {
    for (;;) {
      PulledSource* src = nullptr;
      {
        std::lock_guard lock(flow_mu);
        if (in_flight >= max_in_flight) return;
        for (auto& p : pulled) {
          if (stopping.load()) p.done = true;
          if (!p.done && !p.capturing) {
            src = &p;
            break;
          }
        }
        if (!src) return;
        src->capturing = true;
        ++in_flight;
      }
      arena->execute([this, src] { tasks.run([this, src] { capture_pulled(*src); }); });
    }
  }

  void capture_pulled(PulledSource& src) {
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

  // ---- sources ----------------------------------------------------------------------------------

  MetaPtr wave_meta(int node, int64_t seq, double stamp) {
    auto m = std::make_shared<WaveMeta>();
    m->source = plan.nodes[static_cast<size_t>(node)].id;
    m->seq = seq;
    m->stamp = stamp;
    m->epoch = opt.epoch;
    return m;
  }

  // Runs a source's process(); returns the wave, or null when it produced nothing. Sets eos.
  std::unique_ptr<Wave> capture(int node, int64_t seq, double stamp, bool& eos) {
    const PlanNode& pn = plan.nodes[static_cast<size_t>(node)];
    NodeState& st = *state[static_cast<size_t>(node)];
    auto w = new_wave(node, wave_meta(node, seq, stamp));
    std::vector<Packet> in(pn.inputs.size());
    gather_inputs(pn, *w, in);
    std::span<Packet> outs(w->outputs.data(), pn.spec->outputs.size());
    Context ctx(*pn.spec, in, outs, w->meta, &w->events[0], clock->now(), pn.origins.data());
    auto t0 = std::chrono::steady_clock::now();
    bool failed = false;
    try {
      tbb::this_task_arena::isolate([&] { nodes[static_cast<size_t>(node)]->process(ctx); });
    } catch (const std::exception& e) {
      failed = true;
      for (auto& o : outs) o = Packet();
      st.errors.fetch_add(1, std::memory_order_relaxed);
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
    if (!any) return nullptr;
    // Packets made before set_pose carry the old meta; re-stamping is the source's business, so
    // the pose must be set before the first out() (Context::set_pose documents it).
    publish_latest(nullptr, node, outs);
    return w;
  }

  void source_loop(int node) {
    const PlanNode& pn = plan.nodes[static_cast<size_t>(node)];
    bool live = pn.spec->source == SourceKind::live;
    Node& n = *nodes[static_cast<size_t>(node)];
    double t0 = clock->now();
    for (int64_t seq = 0; !stopping.load(); ++seq) {
      if (opt.max_frames > 0 && seq >= opt.max_frames) break;
      double period = n.period();
      if (period > 0 && !clock->sleep_until(t0 + static_cast<double>(seq) * period)) break;
      if (stopping.load()) break;
      if (!live) {  // file sources wait for a slot before reading: they never drop
        std::unique_lock lock(flow_mu);
        flow_cv.wait(lock, [&] { return in_flight < max_in_flight || stopping.load(); });
        if (stopping.load()) break;
        ++in_flight;
      }
      bool eos = false;
      auto w = capture(node, seq, clock->now(), eos);
      if (!w) {
        if (!live) {
          std::lock_guard lock(flow_mu);
          --in_flight;
          flow_cv.notify_all();
        }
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
  }

  void run_threaded() {
    for (size_t i = 0; i < plan.nodes.size(); ++i) {
      const auto& pn = plan.nodes[i];
      if (pn.spec->source == SourceKind::none) continue;
      if (pn.spec->source == SourceKind::file && nodes[i]->period() <= 0) {
        pulled.push_back({static_cast<int>(i)});
        continue;
      }
      if (pn.spec->source == SourceKind::file) ++waiting_threads;
      source_threads.emplace_back([this, i] { source_loop(static_cast<int>(i)); });
    }
    pulling = !pulled.empty();
    if (pulling) pump();
    for (auto& t : source_threads) t.join();
    source_threads.clear();
    {
      std::unique_lock lock(flow_mu);
      flow_cv.wait(lock, [&] { return idle_locked(); });
    }
    arena->execute([&] { tasks.wait(); });
  }

  // One wave at a time, sources ordered by virtual stamp then id (DESIGN §5).
  void run_deterministic() {
    auto* manual = dynamic_cast<ManualClock*>(clock);
    struct Src {
      int node;
      int64_t seq = 0;
      double stamp = 0;
      bool done = false;
    };
    std::vector<Src> srcs;
    for (size_t i = 0; i < plan.nodes.size(); ++i)
      if (plan.nodes[i].spec->source != SourceKind::none) srcs.push_back({static_cast<int>(i)});
    double origin = clock->now();
    while (!stopping.load()) {
      Src* next = nullptr;
      for (auto& s : srcs)
        if (!s.done && (!next || s.stamp < next->stamp ||
                        (s.stamp == next->stamp && plan.nodes[static_cast<size_t>(s.node)].id < plan.nodes[static_cast<size_t>(next->node)].id)))
          next = &s;
      if (!next) break;
      if (manual) manual->set(origin + next->stamp);
      bool eos = false;
      {
        std::lock_guard lock(flow_mu);
        ++in_flight;
      }
      auto w = capture(next->node, next->seq, origin + next->stamp, eos);
      if (w) {
        admit(std::move(w));
        arena->execute([&] { tasks.wait(); });
      } else {
        std::lock_guard lock(flow_mu);
        --in_flight;
      }
      double period = nodes[static_cast<size_t>(next->node)]->period();
      ++next->seq;
      next->stamp = static_cast<double>(next->seq) * (period > 0 ? period : kDeterministicDefaultPeriod);
      if (eos || (opt.max_frames > 0 && next->seq >= opt.max_frames)) next->done = true;
    }
  }

  void run() {
    is_running = true;
    activate_all();
    try {
      if (opt.deterministic) run_deterministic();
      else run_threaded();
    } catch (...) {
      deactivate_all();
      is_running = false;
      throw;
    }
    deactivate_all();
    is_running = false;
  }
};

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
  impl_->flow_cv.notify_all();
  if (!impl_->opt.clock) impl_->clock->interrupt();  // a caller's clock is the caller's to wake
}
void Runtime::wait() {
  if (impl_->driver.joinable()) impl_->driver.join();
}
bool Runtime::running() const { return impl_->is_running; }
EventBus& Runtime::bus() { return impl_->bus; }
Clock& Runtime::clock() { return *impl_->clock; }
const GraphSpec& Runtime::graph() const { return impl_->graph; }
int64_t Runtime::waves_completed() const { return impl_->completed.load(); }
void Runtime::on_wave(std::function<void(const WaveMeta&)> fn) { impl_->on_wave = std::move(fn); }

int64_t Runtime::drops() const {
  int64_t d = 0;
  for (const auto& s : impl_->state) d += s->drops.load();
  return d;
}

std::vector<NodeStats> Runtime::stats() const {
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

}  // namespace fovea
