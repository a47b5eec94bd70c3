#pragma once
// The runtime (DESIGN §5): waves from sources, trigger/latest inputs, independent nodes of a wave in
// parallel on oneTBB, a bounded number of waves in flight, per-node ordering (sinks see waves in
// order), drop-oldest for live sources, and a deterministic mode on a virtual clock.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/clock.hpp"
#include "engine/events.hpp"
#include "engine/graph.hpp"
#include "engine/registry.hpp"
#include "engine/stats.hpp"

namespace fovea {

struct RunOptions {
  bool deterministic = false;  // virtual clock, one wave at a time, ordered by stamp then source id
  int threads = 0;             // 0: all cores
  int64_t max_frames = 0;      // 0: until every file source ends; else waves per source
  int max_in_flight = 0;       // 0: threads + 1
  int live_queue = 1;          // frames a live source may hold while the graph is busy
  Clock* clock = nullptr;      // null: steady clock (threaded) or a virtual clock (deterministic)
  uint64_t epoch = 1;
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
  const GraphSpec& graph() const;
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
