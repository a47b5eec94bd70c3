#pragma once
// Internals of the runtime, shared by its three parts: runtime.cpp (waves and their execution),
// runtime_tx.cpp (transactions: validate, prepare, commit at a wave boundary) and
// runtime_safety.cpp (command deadlines and the emergency stop). Not installed.
//
// Locking, outermost first:
//   tx_mu    serialises transactions (validation reads the graph under it).
//   gen_mu   the current generation (graph, plan, nodes, state, latest slots). Source threads and
//            the deterministic driver hold it shared while they capture and admit a wave; a
//            commit holds it exclusively, after in-flight waves drained. Waves in flight never
//            take it: the commit waits for them instead (a wave never spans two generations).
//   flow_mu  admission: in_flight, live_pending, pulled sources, holding/paused gates.
//   admit_mu, done_mu, per-slot mutexes: as before, innermost.

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <shared_mutex>
#include <thread>

#include "engine/plan.hpp"
#include "engine/runtime.hpp"
#include "engine/tsan.hpp"

namespace fovea {

inline char tsan_arena_token;  // an address for engine/tsan.hpp edges around task_arena::execute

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

// A command deadline of one input (DESIGN §6, actuator safety).
struct DeadlineState {
  int input = -1;
  double seconds = 0;
  double last_fresh = 0;           // engine clock time of the last fresh packet (or activation)
  Packet last_seen;                // held, so its address cannot be reused by a newer packet
  bool fired = false;              // safe action taken; re-armed by the next fresh packet
};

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
  std::string last_error;  // under error_mu of the runtime
  // Actuators: process() and safe_action() never overlap; deadlines under act_mu.
  std::mutex act_mu;
  std::vector<DeadlineState> deadlines;
};

// A source with its own thread (live cameras, sources with a period). Keyed by node id: it
// outlives commits that keep its node.
struct SourceThread {
  std::string id;
  Node* node = nullptr;      // the instance this thread drives
  int index = -1;            // plan index in the current generation (under gen_mu)
  std::atomic<bool> stop{false};
  bool done = false;         // under flow_mu
  std::thread thread;
};

// A file source without a period: a worker captures its next wave when a slot is free.
struct PulledSource {
  std::string id;
  int node = -1;  // plan index (under gen_mu; stable while captures run: commits drain them)
  int64_t seq = 0;
  bool capturing = false;
  bool done = false;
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
  std::vector<std::unique_ptr<NodeState>> state;
  std::vector<const Origin*> origins;  // per node: its output ports' origins (interned, stable)
  std::map<std::string, std::unique_ptr<Origin[]>> origin_store;
  std::atomic<uint64_t> epoch{1};
  // With the runtime's own SteadyClock, ctx.now() is derived from the timing read of the same
  // call: steady seconds minus this offset (one clock read per node call instead of two).
  bool steady = false;
  double steady_offset = 0;
  size_t turn_cap = 2;
  struct LatestSlot {
    std::mutex mu;
    Packet packet;
  };
  std::vector<std::unique_ptr<LatestSlot>> latest;

  std::unique_ptr<tbb::global_control> parallelism;  // lets the arena have `threads` workers
  std::unique_ptr<tbb::task_arena> arena;
  tbb::task_group tasks;

  mutable std::mutex tx_mu;
  mutable std::shared_mutex gen_mu;
  mutable std::mutex error_mu;

  // Admission: bounded waves in flight, live frames waiting for a slot.
  std::mutex flow_mu;
  std::condition_variable flow_cv;
  int in_flight = 0;
  int max_in_flight = 1;
  std::deque<std::unique_ptr<Wave>> live_pending;
  bool holding = false;      // a commit is draining: no wave may start
  bool paused = false;       // engine.pause: no wave may start unless step_budget > 0
  int64_t step_budget = 0;
  uint64_t generation = 0;   // bumped at every commit (wakes the deterministic driver)
  std::mutex admit_mu;
  uint64_t next_ticket = 0;

  // Completion in ticket order: events and callbacks are published in wave order.
  std::mutex done_mu;
  std::map<uint64_t, std::unique_ptr<Wave>> finished;
  std::map<uint64_t, Wave*> owned;  // admitted, not yet finished
  uint64_t next_to_publish = 0;
  std::atomic<int64_t> completed{0};
  std::function<void(const WaveMeta&)> on_wave;
  std::function<void(int64_t)> on_boundary;

  std::vector<PulledSource> pulled;  // guarded by flow_mu
  std::map<std::string, std::unique_ptr<SourceThread>> source_threads;  // under gen_mu
  std::vector<std::unique_ptr<SourceThread>> retired_threads;           // to join (under flow_mu)
  bool threaded_running = false;     // run_threaded is between start and shutdown (under flow_mu)

  // Deterministic driver: per source id, its next seq and virtual stamp (under gen_mu).
  struct DetSource {
    int64_t seq = 0;
    double stamp = 0;
    bool done = false;
  };
  std::map<std::string, DetSource> det;
  double det_origin = 0;
  double det_now = 0;  // virtual seconds since det_origin of the last wave

  // Safety (runtime_safety.cpp).
  std::atomic<bool> estopped{false};
  std::atomic<bool> watchdog_stop{false};
  std::thread watchdog;

  std::atomic<bool> stopping{false};
  std::atomic<bool> is_running{false};
  std::thread driver;

  Impl(const Registry& r, GraphSpec g, RunOptions o) : registry(r), graph(std::move(g)), opt(o) {}

  // runtime.cpp: set-up and the generation's tables
  void build();
  void install_generation();  // origins, latest slots, states for `plan` (after build or commit)
  const Origin* intern_origins(const PlanNode& pn, const std::string& type);
  void activate_node(size_t i);
  void activate_all();
  void deactivate_all();

  // runtime.cpp: waves
  // Runs f inside the arena and waits. A non-arena thread's functor is run by a worker through
  // libtbb's uninstrumented hand-off: the worker's read of the functor is not instrumented
  // (InArena), and the global token gives TSan the edges both ways.
  template <class F>
  struct InArena {
    F* f;
    FOVEA_NO_TSAN void operator()() const {
      F* local = f;
      run(local);
    }
    static void run(F* local) {
      tsan_acquire(&tsan_arena_token);
      (*local)();
      tsan_release(&tsan_arena_token);
    }
  };
  template <class F>
  void in_arena(F&& f) {
    tsan_release(&tsan_arena_token);
    arena->execute(InArena<std::remove_reference_t<F>>{&f});
    tsan_acquire(&tsan_arena_token);
  }
  // Runs f on the arena; `key` is what the task works on (a happens-before edge for TSan).
  template <class F>
  void spawn(const void* key, F&& f) {
    tsan_release(key);
    tasks.run(Spawned<std::decay_t<F>>{this, key, std::forward<F>(f)});
  }
  // The task object TBB runs. TBB builds it in its own memory and hands it to a worker through
  // queues TSan cannot see, so the worker's first read of its members would be reported as a
  // race; that read copies them to the worker's stack, uninstrumented, and everything after it
  // is ordered by the release/acquire on `key`.
  template <class F>
  struct Spawned {
    Impl* impl;
    const void* key;
    F f;
    FOVEA_NO_TSAN void operator()() const {
      Impl* self = impl;
      const void* k = key;
      F local = f;
      run_spawned(self, k, local);
    }
    static void run_spawned(Impl* self, const void* k, F& local) {
      tsan_acquire(k);
      local();
      tsan_release(&self->tasks);
    }
  };
  void gather_inputs(const PlanNode& pn, const Wave& w, std::span<Packet> in);
  void publish_latest(Wave* w, int node, std::span<const Packet> outs);
  void error_event(std::vector<Event>& events, const std::string& node, const WaveMeta& m, const std::string& what);
  void call_node(int node, Context& ctx, std::span<Packet> in);  // deadlines, estop, isolate
  void run_local(Wave* w, int local);
  void arrive(NodeState& st, int64_t index, int node, std::vector<std::pair<Wave*, int>>& ready);
  void pass_turn(int node, Wave* w, int local, std::vector<std::pair<Wave*, int>>& ready);
  void execute(Wave* w, int local);
  void finish_local(Wave* w, int local, std::vector<std::pair<Wave*, int>>& ready);
  std::unique_ptr<Wave> new_wave(int source, MetaPtr meta);
  void admit(std::unique_ptr<Wave> owned_wave);
  void complete(Wave* w);
  bool idle_locked() const;
  bool gate_open_locked() const { return !holding && (!paused || step_budget > 0); }
  void take_step_locked() {
    if (paused && step_budget > 0) --step_budget;
  }
  void notify_flow();
  void pump();
  void capture_pulled(PulledSource& src);
  MetaPtr wave_meta(int node, int64_t seq, double stamp);
  std::unique_ptr<Wave> capture(int node, int64_t seq, double stamp, bool& eos);
  void source_loop(SourceThread* t);
  void start_sources_locked();  // threads and pulled entries for sources not yet driven
  void run_threaded();
  void run_deterministic();
  void run();

  // runtime_tx.cpp
  TxResult transact(const std::vector<Edit>& edits, const TxOptions& options);
  std::optional<json> describe(const std::string& node) const;

  // runtime_safety.cpp
  void arm_deadlines(size_t node, double now);
  void note_fresh(size_t node, std::span<Packet> in, double now);  // under act_mu
  void check_deadlines(double now);
  void start_watchdog();
  void stop_watchdog();
  void estop(const std::string& reason);
  void release_estop();
  void publish_now(Event e);
};

}  // namespace fovea
