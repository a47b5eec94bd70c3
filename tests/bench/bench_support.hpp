#pragma once
// What the benchmarks share (DESIGN §12): graphs built in code, one timed Runtime::run() per
// benchmark iteration, and a main() whose defaults suit a noisy machine.
//
// Every benchmark here reports the engine beside a baseline measured in the same run; compare
// medians of the same run, never figures from different runs (tests/bench/summarize.py does it).

#include <benchmark/benchmark.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/graph.hpp"
#include "engine/runtime.hpp"

namespace fovea::bench {

// "node.port" → PortRef.
inline PortRef port(const std::string& ref) {
  auto dot = ref.find('.');
  if (dot == std::string::npos) throw std::invalid_argument("not node.port: " + ref);
  return {ref.substr(0, dot), ref.substr(dot + 1)};
}

inline void add_node(GraphSpec& g, const std::string& id, const std::string& type, json params = json::object()) {
  NodeDecl n;
  n.id = id;
  n.type = type;
  n.params = std::move(params);
  n.pointer = "/nodes/" + id;
  g.nodes[id] = std::move(n);
}

inline void add_edge(GraphSpec& g, const std::string& from, const std::string& to) {
  EdgeDecl e;
  e.from = port(from);
  e.to = port(to);
  e.pointer = "/edges/" + std::to_string(g.edges.size());
  g.edges.push_back(std::move(e));
}

// Validation fills in default parameters; a benchmark graph that does not validate is a bug here.
inline void validate_or_throw(GraphSpec& g, const Registry& registry) {
  Diagnostics errors = validate_graph(g, registry);
  if (errors.empty()) return;
  std::string what = "benchmark graph " + g.name + " does not validate:";
  for (const auto& d : errors) what += "\n  " + format(d);
  throw std::logic_error(what);
}

// One iteration = one Runtime::run() of `options.max_frames` waves. A Runtime runs once, so each
// iteration builds a new one; building (node configure, arena) and tearing down are not timed.
// Returns false, having marked the benchmark failed, when a run completed the wrong number of waves.
inline bool run_graph_iterations(benchmark::State& state, const Registry& registry, const GraphSpec& graph,
                                 const RunOptions& options) {
  for (auto _ : state) {
    state.PauseTiming();
    auto runtime = std::make_unique<Runtime>(registry, graph, options);
    state.ResumeTiming();
    runtime->run();
    state.PauseTiming();
    const int64_t waves = runtime->waves_completed();
    runtime.reset();
    state.ResumeTiming();
    if (waves != options.max_frames) {
      state.SkipWithError(
          ("completed " + std::to_string(waves) + " waves of " + std::to_string(options.max_frames)).c_str());
      return false;
    }
  }
  return true;
}

// Seconds per unit, `units` per iteration, on the benchmark's clock (real time: the work runs on
// worker threads, so the calling thread's CPU time says nothing).
inline benchmark::Counter per_unit(double units) {
  return benchmark::Counter(units, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// main(): repetitions with medians, interleaved at random so that a burst of load on the shared
// machine hits the engine and its baseline alike. Flags on the command line come later in argv,
// so they override these defaults (Google Benchmark keeps the last value of a flag).
inline int bench_main(int argc, char** argv) {
  static char repetitions[] = "--benchmark_repetitions=5";
  static char aggregates[] = "--benchmark_report_aggregates_only=true";
  static char interleave[] = "--benchmark_enable_random_interleaving=true";
  std::vector<char*> args{argv[0], repetitions, aggregates, interleave};
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  int n = static_cast<int>(args.size());
  args.push_back(nullptr);
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace fovea::bench
