// bench_rewire — switch latency while 640×480 frames stream at full speed (issue 3, DESIGN §6),
// beside the same graph streaming without switches, in the same run.
//
//   camera (bench.camera, full speed) → gray (color.convert, to gray)
//     → open (morph.filter: open, 5×5 ellipse) [→ grow (morph.filter: dilate, 3×3)] → sink
//
// BM_Stream (the baseline): no switches. ms_per_frame is the frame period at full speed
// (1 / frames per second at the sink); latency_p50/p99_ms is a frame's time from capture (its
// wave stamp) to the sink.
//
// BM_Switch: one iteration = one switch, its time (manual) is the switch latency: from the `tx`
// request (edits as JSON text, parsed by parse_edits, then Runtime::transact) to the first packet
// of the new epoch at the sink (packet meta().epoch), on the engine clock. Between two switches
// 1–6 frames (random, fixed seed) reach the sink, so switches fall anywhere in the frame cycle.
// Edits: 0 = set_param open.size 5 ↔ 7 (not dynamic: the node is replaced inside the commit),
// 1 = apply of a whole graph, alternately with and without `grow` (a node added or removed,
// edges rewired), 2 = both alternately. Target (issue 3): p50 and p99 ≤ one frame period + 1 ms.
// Where the time goes, medians: commit_p50 (until transact() returned; it also joins retired
// source threads and publishes graph.changed, so it may end after the first new packet),
// captured_p50 (until the first wave of the new epoch was captured: validation, prepare, the
// drain of the waves in flight, the swap), trip_p50 (that wave's capture to the sink; compare
// BM_Stream latency_p50_ms) and dry_run_p50 (the same request as a dry run, untimed: parsing and
// validation alone). Each repetition makes kSwitches switches (fixed, so p99 has enough samples).
// via:1 sends the same request as the `tx` op over the control socket (ControlClient →
// ControlSocket → ControlServer, in this process), as a client of `fovea serve` would.
//
// The sink checks that epochs never go backwards and that each switch's epoch arrives; a failure
// marks the benchmark failed. Frames: bench_support.hpp camera_frames() (TUD-Campus when present;
// counter real_frames).

#include <opencv2/core.hpp>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "engine/control_client.hpp"
#include "engine/registry.hpp"
#include "engine/runtime.hpp"
#include "engine/transaction.hpp"
#include "operators/register.hpp"
#include "tests/bench/bench_support.hpp"

namespace fovea::bench {
namespace {

constexpr int64_t kWarmup = 32;  // frames at the sink before measuring
constexpr int64_t kBatch = 8;    // frames per BM_Stream iteration
constexpr double kTimeout = 10;  // seconds to wait for the sink before failing
constexpr int kSwitches = 300;   // per BM_Switch repetition, whatever --benchmark_min_time says

// What the sink saw, for the benchmark thread. One per process: benchmarks run one at a time.
class SinkRecord {
 public:
  void reset() {
    std::lock_guard lock(mu_);
    frames_ = 0;
    newest_ = 0;
    first_ = {};
    regressions_ = 0;
    collect_ = false;
    latencies_.clear();
  }
  void arrived(uint64_t epoch, double stamp, double now) {
    {
      std::lock_guard lock(mu_);
      ++frames_;
      if (epoch > newest_) {
        newest_ = epoch;
        first_ = {stamp, now};
      } else if (epoch < newest_) {
        ++regressions_;
      }
      if (collect_) latencies_.push_back(now - stamp);
    }
    cv_.notify_all();
  }
  bool wait_frames(int64_t n) {
    std::unique_lock lock(mu_);
    return cv_.wait_for(lock, std::chrono::duration<double>(kTimeout), [&] { return frames_ >= n; });
  }
  // The first packet of an epoch: its wave's capture stamp and when it reached the sink (engine clock).
  struct First {
    double stamp = -1, arrived = -1;
  };
  // Waits for the first packet of `epoch`; arrived < 0 when it did not come.
  First wait_epoch(uint64_t epoch) {
    std::unique_lock lock(mu_);
    if (!cv_.wait_for(lock, std::chrono::duration<double>(kTimeout), [&] { return newest_ >= epoch; })) return {};
    return newest_ == epoch ? first_ : First{};
  }
  void collect(bool on) {
    std::lock_guard lock(mu_);
    collect_ = on;
  }
  std::vector<double> latencies() {
    std::lock_guard lock(mu_);
    return latencies_;
  }
  int64_t frames() {
    std::lock_guard lock(mu_);
    return frames_;
  }
  int64_t regressions() {
    std::lock_guard lock(mu_);
    return regressions_;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  int64_t frames_ = 0;
  uint64_t newest_ = 0;
  First first_;
  int64_t regressions_ = 0;
  bool collect_ = false;
  std::vector<double> latencies_;
};

SinkRecord g_sink;

// bench.epoch_sink — tells the benchmark when each frame and each new epoch arrives.
class EpochSink final : public Node {
 public:
  static constexpr In<cv::Mat> kIn{0};
  static NodeSpec spec() {
    return SpecBuilder("bench.epoch_sink", "Records the arrival time and epoch of every frame.")
        .input(kIn, "image", InputMode::trigger, "any image");
  }
  void process(Context& ctx) override {
    if (ctx.in(kIn) != nullptr) g_sink.arrived(ctx.wave().epoch, ctx.wave().stamp, ctx.now());
  }
};

const Registry& rewire_registry() {
  static const Registry registry = [] {
    Registry r;
    register_builtin_operators(r);
    r.add<LoopingCamera>();
    r.add<EpochSink>();
    return r;
  }();
  return registry;
}

// The streamed graph; with `grow`, a dilation between the opening and the sink.
json rewire_graph(bool grow, int open_size = 5) {
  json g = {
      {"fovea", 1},
      {"name", "rewire"},
      {"nodes",
       {{"camera", {{"type", "bench.camera"}}},
        {"gray", {{"type", "color.convert"}, {"params", {{"to", "gray"}}}}},
        {"open", {{"type", "morph.filter"}, {"params", {{"op", "open"}, {"size", open_size}, {"shape", "ellipse"}}}}},
        {"sink", {{"type", "bench.epoch_sink"}}}}},
      {"edges", json::array({edge("camera.image", "gray.image"), edge("gray.image", "open.image")})}};
  if (grow) {
    g["nodes"]["grow"] = {{"type", "morph.filter"}, {"params", {{"op", "dilate"}, {"size", 3}, {"shape", "rect"}}}};
    g["edges"].push_back(edge("open.image", "grow.image"));
    g["edges"].push_back(edge("grow.image", "sink.image"));
  } else {
    g["edges"].push_back(edge("open.image", "sink.image"));
  }
  return g;
}

RunOptions stream_options(int threads) {
  RunOptions o;
  o.threads = threads;
  return o;  // max_frames 0: the camera never ends; stop() ends the run
}

// The graph of the running Runtime, started, with kWarmup frames through it (the sink reset).
std::unique_ptr<Runtime> start_streaming(benchmark::State& state, int threads) {
  cv::setNumThreads(1);  // one OpenCV thread inside nodes (docs/benchmarks.md)
  auto rt = std::make_unique<Runtime>(rewire_registry(), graph_or_throw(rewire_graph(false), rewire_registry()),
                                      stream_options(threads));
  g_sink.reset();
  rt->start();
  if (!g_sink.wait_frames(kWarmup)) state.SkipWithError("the stream did not start");
  state.counters["real_frames"] = camera_frames().real ? 1 : 0;
  return rt;
}

void stop(Runtime& rt) {
  rt.stop();
  rt.wait();
}

// Args: {graph threads}
void BM_Stream(benchmark::State& state) {
  auto rt = start_streaming(state, static_cast<int>(state.range(0)));
  g_sink.collect(true);
  const int64_t first = g_sink.frames();
  const double t0 = rt->clock().now();
  int64_t target = first;
  for (auto _ : state) {
    target += kBatch;
    if (!g_sink.wait_frames(target)) {
      state.SkipWithError("the stream stalled");
      break;
    }
  }
  const double elapsed = rt->clock().now() - t0;
  const int64_t frames = g_sink.frames() - first;
  g_sink.collect(false);
  stop(*rt);
  const std::vector<double> latencies = g_sink.latencies();
  state.counters["ms_per_frame"] = elapsed / static_cast<double>(frames) * 1e3;
  state.counters["fps"] = static_cast<double>(frames) / elapsed;
  state.counters["latency_p50_ms"] = quantile(latencies, 0.5) * 1e3;
  state.counters["latency_p99_ms"] = quantile(latencies, 0.99) * 1e3;
}

// The next switch of kind `edit` as the request text a client sends: a JSON array of edits.
class Switches {
 public:
  explicit Switches(int edit) : edit_(edit) {}
  std::string next() {
    bool apply = edit_ == 1 || (edit_ == 2 && count_ % 2 == 1);
    ++count_;
    json edits = json::array();
    if (apply) {
      grow_ = !grow_;
      size_ = 5;
      edits.push_back({{"op", "apply"}, {"graph", rewire_graph(grow_, size_)}});
    } else {
      size_ = size_ == 5 ? 7 : 5;
      edits.push_back({{"op", "set_param"}, {"node", "open"}, {"param", "size"}, {"value", size_}});
    }
    return edits.dump();
  }

 private:
  int edit_;
  int64_t count_ = 0;
  bool grow_ = false;
  int size_ = 5;
};

// The running graph's control socket and one client connected to it.
struct ControlPath {
  ServedSocket served;
  control::ControlClient client;
  explicit ControlPath(Runtime& rt)
      : served(rt, rewire_registry()), client(control::ControlClient::connect_unix(served.path())) {}
  // The `tx` op with these edits; the epoch after it, or 0 when it failed (`error` says why).
  uint64_t tx(const std::string& edits, std::string& error) {
    json reply = client.request("tx", {{"edits", json::parse(edits)}});
    if (reply.value("ok", false)) return reply["result"].value("epoch", uint64_t{0});
    error = reply.dump();
    return 0;
  }
};

// Args: {edit (0 set_param, 1 apply, 2 both alternately), graph threads, via (0: Runtime::transact
// in process, 1: the `tx` op over the control socket)}
void BM_Switch(benchmark::State& state) {
  auto rt = start_streaming(state, static_cast<int>(state.range(1)));
  std::unique_ptr<ControlPath> control;
  if (state.range(2) == 1) control = std::make_unique<ControlPath>(*rt);
  Switches switches(static_cast<int>(state.range(0)));
  std::mt19937 rng(20261214);
  std::uniform_int_distribution<int> gap(1, 6);
  std::vector<double> latency, commit, captured, trip, dry;
  TxOptions dry_run;
  dry_run.dry_run = true;
  const int64_t first_frame = g_sink.frames();
  const double start = rt->clock().now();
  for (auto _ : state) {
    if (!g_sink.wait_frames(g_sink.frames() + gap(rng))) {
      state.SkipWithError("the stream stalled");
      break;
    }
    const std::string request = switches.next();
    Diagnostics errors;
    // Untimed: the same request as a dry run, i.e. what parsing and validation cost alone.
    const double d0 = rt->clock().now();
    if (auto edits = parse_edits(json::parse(request), "/args/edits", errors)) rt->transact(*edits, dry_run);
    dry.push_back(rt->clock().now() - d0);

    const double t0 = rt->clock().now();
    uint64_t epoch = 0;
    std::string failure;
    if (control) {
      epoch = control->tx(request, failure);
    } else {
      auto edits = parse_edits(json::parse(request), "/args/edits", errors);
      TxResult r = edits ? rt->transact(*edits) : TxResult{};
      if (r.ok) epoch = r.epoch;
      else failure = r.message();
    }
    const double committed = rt->clock().now();
    if (epoch == 0) {
      state.SkipWithError(("transaction failed: " + failure).c_str());
      break;
    }
    const SinkRecord::First first = g_sink.wait_epoch(epoch);
    if (first.arrived < 0) {
      state.SkipWithError(("no packet of epoch " + std::to_string(epoch) + " reached the sink").c_str());
      break;
    }
    latency.push_back(first.arrived - t0);
    commit.push_back(committed - t0);
    captured.push_back(first.stamp - t0);
    trip.push_back(first.arrived - first.stamp);
    state.SetIterationTime(first.arrived - t0);
  }
  const double elapsed = rt->clock().now() - start;
  const int64_t frames = g_sink.frames() - first_frame;
  control.reset();
  stop(*rt);
  if (g_sink.regressions() != 0)
    state.SkipWithError(
        (std::to_string(g_sink.regressions()) + " packets of an older epoch after a newer one").c_str());
  state.counters["p50_ms"] = quantile(latency, 0.5) * 1e3;
  state.counters["p99_ms"] = quantile(latency, 0.99) * 1e3;
  state.counters["max_ms"] = quantile(latency, 1.0) * 1e3;
  state.counters["commit_p50_ms"] = quantile(commit, 0.5) * 1e3;
  state.counters["commit_p99_ms"] = quantile(commit, 0.99) * 1e3;
  state.counters["captured_p50_ms"] = quantile(captured, 0.5) * 1e3;
  state.counters["trip_p50_ms"] = quantile(trip, 0.5) * 1e3;
  state.counters["dry_run_p50_ms"] = quantile(dry, 0.5) * 1e3;
  state.counters["switches"] = static_cast<double>(latency.size());
  state.counters["fps"] = static_cast<double>(frames) / elapsed;  // while switching
}

BENCHMARK(BM_Stream)->ArgNames({"threads"})->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Switch)
    ->ArgNames({"edit", "threads", "via"})
    ->Args({0, 2, 0})
    ->Args({1, 2, 0})
    ->Args({2, 2, 0})
    ->Args({2, 1, 0})
    ->Args({2, 2, 1})
    ->Iterations(kSwitches)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fovea::bench

int main(int argc, char** argv) { return fovea::bench::bench_main(argc, argv); }
