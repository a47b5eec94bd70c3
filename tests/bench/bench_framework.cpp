// bench_framework — the framework's cost per node hop (DESIGN §5: "well under a microsecond").
//
// A file source emits K tiny packets; each wave runs through a chain of N pass-through nodes
// (N = 1 … 64) that forward the packet they receive, so no hop allocates. Beside it, in the same
// run, two raw oneTBB flow graphs of the same shape:
//   * RawTbbPut:     serial function_nodes passing a shared_ptr, fed by a loop of K try_put and
//                    one wait_for_all (every frame in flight at once);
//   * RawTbbBounded: the same chain behind an input_node and a limiter_node that lets as many
//                    frames into the chain as the runtime lets waves fly (threads + 1), which is
//                    what a Fovea file source does.
// Counters: ns_per_hop = elapsed / (K · N), ns_per_frame = elapsed / K (both on real time; the
// console prints seconds with SI prefixes, "312n" is 312 ns). tests/bench/summarize.py prints the
// medians side by side with the ratios.

#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>

#include <memory>
#include <string>
#include <vector>

#include "engine/registry.hpp"
#include "engine/runtime.hpp"
#include "tests/bench/bench_support.hpp"

namespace fovea::bench {
namespace {

constexpr int64_t kFrames = 2000;  // waves per iteration

// bench.tokens — a file source: one packet per wave holding its frame number.
class TokenSource final : public Node {
 public:
  static constexpr Out<JsonValue> kOut{0};
  static NodeSpec spec() {
    return SpecBuilder("bench.tokens", "Emits one tiny packet per wave (its frame number).")
        .source(SourceKind::file)
        .output(kOut, "out", "the frame number");
  }
  void process(Context& ctx) override { ctx.out(kOut, JsonValue{json(ctx.wave().seq)}); }
};

// bench.pass — forwards the packet it receives: the framework's work and nothing else.
class PassThrough final : public Node {
 public:
  static constexpr In<AnyPacket> kIn{0};
  static constexpr Out<AnyPacket> kOut{0};
  static NodeSpec spec() {
    return SpecBuilder("bench.pass", "Forwards its input unchanged.")
        .input(kIn, "in", InputMode::trigger, "any packet")
        .output(kOut, "out", "the same packet");
  }
  void process(Context& ctx) override { ctx.forward(kOut.index, ctx.packet(kIn.index)); }
};

const Registry& bench_registry() {
  static const Registry registry = [] {
    Registry r;
    r.add<TokenSource>();
    r.add<PassThrough>();
    return r;
  }();
  return registry;
}

// src → p00 → p01 → … → p<N-1>
GraphSpec chain_graph(int n) {
  GraphSpec g;
  g.name = "chain-" + std::to_string(n);
  add_node(g, "src", "bench.tokens");
  std::string prev = "src.out";
  for (int i = 0; i < n; ++i) {
    std::string id = (i < 10 ? "p0" : "p") + std::to_string(i);
    add_node(g, id, "bench.pass");
    add_edge(g, prev, id + ".in");
    prev = id + ".out";
  }
  validate_or_throw(g, bench_registry());
  return g;
}

void set_counters(benchmark::State& state, int hops) {
  state.counters["ns_per_hop"] = per_unit(static_cast<double>(kFrames * hops));
  state.counters["ns_per_frame"] = per_unit(static_cast<double>(kFrames));
}

// Args: {N, threads}
void BM_Fovea(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  RunOptions options;
  options.deterministic = false;
  options.threads = static_cast<int>(state.range(1));
  options.max_frames = kFrames;
  const GraphSpec graph = chain_graph(n);
  if (run_graph_iterations(state, bench_registry(), graph, options)) set_counters(state, n);
}

// ---- raw oneTBB baselines -------------------------------------------------------------------

using Token = std::shared_ptr<const int64_t>;  // a reference-counted value, like a Packet
using Hop = tbb::flow::function_node<Token, Token>;

// Serial nodes, as the runtime runs each node for one wave at a time and in wave order.
std::vector<std::unique_ptr<Hop>> hop_chain(tbb::flow::graph& g, int n) {
  std::vector<std::unique_ptr<Hop>> hops;
  for (int i = 0; i < n; ++i) {
    hops.push_back(std::make_unique<Hop>(g, tbb::flow::serial, [](const Token& t) { return t; }));
    if (i > 0) tbb::flow::make_edge(*hops[static_cast<size_t>(i) - 1], *hops.back());
  }
  return hops;
}

// Runs `body` on an arena of `threads` (the calling thread is one of them), as the runtime's
// arena has `threads` workers.
template <class Body>
void in_arena(int threads, Body&& body) {
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  tbb::task_arena arena(threads);
  arena.execute(body);
}

void BM_RawTbbPut(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  in_arena(static_cast<int>(state.range(1)), [&] {
    tbb::flow::graph g;
    auto hops = hop_chain(g, n);
    for (auto _ : state) {
      for (int64_t k = 0; k < kFrames; ++k) hops.front()->try_put(std::make_shared<const int64_t>(k));
      g.wait_for_all();
    }
  });
  set_counters(state, n);
}

void BM_RawTbbBounded(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  in_arena(threads, [&] {
    tbb::flow::graph g;
    int64_t next = 0;
    tbb::flow::input_node<Token> source(g, [&](tbb::flow_control& fc) -> Token {
      if (next >= kFrames) {
        fc.stop();
        return {};
      }
      return std::make_shared<const int64_t>(next++);
    });
    tbb::flow::limiter_node<Token> limit(g, static_cast<size_t>(threads) + 1);
    // N - 1 hops pass the token on; the last hop hands the limiter its slot back.
    auto hops = hop_chain(g, n - 1);
    tbb::flow::function_node<Token, tbb::flow::continue_msg> last(
        g, tbb::flow::serial, [](const Token&) { return tbb::flow::continue_msg(); });
    tbb::flow::make_edge(source, limit);
    if (hops.empty()) {
      tbb::flow::make_edge(limit, last);
    } else {
      tbb::flow::make_edge(limit, *hops.front());
      tbb::flow::make_edge(*hops.back(), last);
    }
    tbb::flow::make_edge(last, limit.decrementer());
    for (auto _ : state) {
      next = 0;
      source.activate();
      g.wait_for_all();
    }
  });
  set_counters(state, n);
}

void chain_args(benchmark::internal::Benchmark* b) {
  b->ArgNames({"nodes", "threads"});
  for (int threads : {1, 2})
    for (int n : {1, 2, 4, 8, 16, 32, 64}) b->Args({n, threads});
  b->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_Fovea)->Apply(chain_args);
BENCHMARK(BM_RawTbbPut)->Apply(chain_args);
BENCHMARK(BM_RawTbbBounded)->Apply(chain_args);

}  // namespace
}  // namespace fovea::bench

int main(int argc, char** argv) { return fovea::bench::bench_main(argc, argv); }
