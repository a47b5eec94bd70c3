#pragma once
// The runtime (DESIGN §5): waves from sources, trigger/latest inputs, independent nodes of a wave in
// parallel on oneTBB, a bounded number of waves in flight, per-node ordering (sinks see waves in
// order), drop-oldest for live sources, and a deterministic mode on a virtual clock.

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/clock.hpp"
#include "engine/events.hpp"
#include "engine/graph.hpp"
#include "engine/registry.hpp"
#include "engine/stats.hpp"
#include "engine/transaction.hpp"

namespace fovea {

struct RunOptions {
  bool deterministic = false;  // virtual clock, one wave at a time, ordered by stamp then source id
  int threads = 0;             // 0: all cores
  int64_t max_frames = 0;      // 0: until every file source ends; else waves per source
  int max_in_flight = 0;       // 0: threads + 1
  int live_queue = 1;          // frames a live source may hold while the graph is busy
  Clock* clock = nullptr;      // null: steady clock (threaded) or a virtual clock (deterministic)
  uint64_t epoch = 1;
  // Keep running when every source has ended (fovea serve: a later transaction may add one);
  // run() then returns only after stop().
  bool keep_alive = false;
};

class Runtime {
 public:
  // Builds and configures every node of a validated graph. Throws ConfigError naming the node.
  Runtime(const Registry& registry, GraphSpec graph, RunOptions options);
  ~Runtime();
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  // Runs until every source ended (or max_frames), or stop(). Blocking.
  void run();
  // Asynchronous form: start() returns at once; wait() blocks until the run ends.
  void start();
  void stop();  // thread-safe; sources stop producing, waves in flight finish
  void wait();
  bool running() const;

  EventBus& bus();
  Clock& clock();
  std::vector<NodeStats> stats() const;
  void reset_stats();
  // The graph of the current epoch (a copy: a commit may replace it at any time).
  GraphSpec graph() const;
  json graph_json() const;  // GraphSpec::to_json of the current graph
  uint64_t epoch() const;

  // ---- changing the running graph (DESIGN §6) ----
  // A commit waits for the waves in flight, so never call transact() (or anything that waits for
  // a commit) from a node's process(), an event handler or on_wave: queue the work instead.
  // Thread-safe; transactions are serialised. Validates, prepares new nodes on the calling
  // thread while the graph keeps running, then commits between two waves. Callable before
  // run()/start() too (commits at once). Inside an on_boundary hook it commits inline.
  TxResult transact(const std::vector<Edit>& edits, const TxOptions& options = {});
  // Node spec, parameters, lifecycle state and stats; nullopt when there is no such node.
  std::optional<json> describe(const std::string& node) const;
  // A parameter's current value; nullopt when the node or the parameter does not exist.
  std::optional<json> param(const std::string& node, const std::string& name) const;

  // ---- flow control ----
  void pause();           // no new waves start; waves in flight finish
  void resume();
  void step(int waves);   // while paused: let this many more waves start
  bool paused() const;
  // Emergency stop: every node with a command deadline takes its safe action at once, an
  // `engine.estop` event is published, and those nodes stay stopped (their commands are
  // withheld) until release_estop().
  void estop(const std::string& reason = "estop");
  void release_estop();
  bool estopped() const;

  // Deterministic mode: called by the driver between two waves (nothing in flight) with the
  // number of waves completed so far; transact() inside it commits at once. Rewire scripts.
  void on_boundary(std::function<void(int64_t waves_completed)> fn);
  // Total frames dropped by live sources.
  int64_t drops() const;
  int64_t waves_completed() const;
  // Called after each wave completes, in wave order (progress lines).
  void on_wave(std::function<void(const WaveMeta&)> fn);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace fovea
