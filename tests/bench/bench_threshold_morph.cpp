// bench_threshold_morph — a segmentation clean-up graph over 640×480 BGR frames held in memory,
// beside a hand-written OpenCV loop making the same calls on the same frames, in the same run.
//
//   frames (bench.frames) → gray (color.convert, to gray) → thr (bench.threshold)
//     → open (morph.filter: open, 5×5 ellipse) → count (bench.count_nonzero)
//
// The sink adds up the non-zero pixels so nothing can be optimised away, and each run checks that
// the graph counted exactly what the loop counted. The loop comes in two forms: `reuse` keeps its
// output Mats between frames, as a hand-written loop would; `fresh` allocates them per frame, as
// graph nodes must (a packet is immutable once sent). Counter: ms_per_frame (real time).
//
// Args: graph threads (Fovea only) and cv_threads, the cv::setNumThreads() in force for engine and
// loop alike. cv_threads = 1 is the single-threaded comparison; 2 lets OpenCV parallelise inside
// each call on its own TBB arena (DESIGN §14), nested inside the graph's.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <atomic>
#include <string>
#include <vector>

#include "engine/registry.hpp"
#include "engine/runtime.hpp"
#include "operators/register.hpp"
#include "tests/bench/bench_support.hpp"

namespace fovea::bench {
namespace {

constexpr int kDistinctFrames = 8;
constexpr int64_t kFrames = 64;  // waves per iteration: each distinct frame 8 times
constexpr double kLevel = 100;   // threshold on gray
constexpr int kKernel = 5;       // opening kernel, pixels

// Synthetic scenes: a dim gradient, bright and dark filled shapes, Gaussian noise (σ = 12) that
// leaves specks around the threshold for the opening to remove. Same seed, same frames.
const std::vector<cv::Mat>& frames() {
  static const std::vector<cv::Mat> all = synthetic_scenes(SceneRecipe{}, kDistinctFrames);
  return all;
}

// bench.threshold — cv::threshold, binary, to 0/255 (no colour threshold operator exists yet).
class Threshold final : public Node {
 public:
  static constexpr In<cv::Mat> kIn{0};
  static constexpr Out<cv::Mat> kOut{0};
  static NodeSpec spec() {
    return SpecBuilder("bench.threshold", "Binary threshold of a gray image.")
        .input(kIn, "image", InputMode::trigger, "mono8 image")
        .output(kOut, "image", "mask: 255 above level, else 0")
        .number("level", kLevel, 0, 255, "threshold");
  }
  void configure(const Params& p) override { level_ = p.get<double>("level"); }
  void process(Context& ctx) override {
    cv::Mat out;
    cv::threshold(*ctx.in(kIn), out, level_, 255, cv::THRESH_BINARY);
    ctx.out(kOut, std::move(out));
  }

 private:
  double level_ = kLevel;
};

std::atomic<int64_t> g_counted{0};  // what bench.count_nonzero has added up since reset

// bench.count_nonzero — a sink adding up the non-zero pixels of every mask it receives.
class CountNonZero final : public Node {
 public:
  static constexpr In<cv::Mat> kIn{0};
  static NodeSpec spec() {
    return SpecBuilder("bench.count_nonzero", "Adds up the non-zero pixels of its input.")
        .input(kIn, "image", InputMode::trigger, "mask");
  }
  void process(Context& ctx) override {
    g_counted.fetch_add(cv::countNonZero(*ctx.in(kIn)), std::memory_order_relaxed);
  }
};

const Registry& bench_registry() {
  static const Registry registry = [] {
    MemoryFrames::frames = &frames();
    Registry r;
    register_builtin_operators(r);
    r.add<MemoryFrames>();
    r.add<Threshold>();
    r.add<CountNonZero>();
    return r;
  }();
  return registry;
}

GraphSpec threshold_morph_graph() {
  GraphSpec g;
  g.name = "threshold-morph";
  add_node(g, "frames", "bench.frames");
  add_node(g, "gray", "color.convert", {{"to", "gray"}});
  add_node(g, "thr", "bench.threshold", {{"level", kLevel}});
  add_node(g, "open", "morph.filter", {{"op", "open"}, {"size", kKernel}, {"shape", "ellipse"}});
  add_node(g, "count", "bench.count_nonzero");
  add_edge(g, "frames.image", "gray.image");
  add_edge(g, "gray.image", "thr.image");
  add_edge(g, "thr.image", "open.image");
  add_edge(g, "open.image", "count.image");
  validate_or_throw(g, bench_registry());
  return g;
}

// The same calls, frame by frame, as the graph's nodes make them (morph.filter: anchor (-1, -1),
// one iteration, default border). `fresh` drops the outputs before each frame, so OpenCV allocates
// them anew, as it does for the nodes; the kernel is made once, as morph.filter makes it.
struct OpenCvLoop {
  bool fresh = false;
  cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(kKernel, kKernel));
  cv::Mat gray, mask, opened;
  int64_t frame(const cv::Mat& bgr) {
    if (fresh) gray = mask = opened = cv::Mat();
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    cv::threshold(gray, mask, kLevel, 255, cv::THRESH_BINARY);
    cv::morphologyEx(mask, opened, cv::MORPH_OPEN, kernel, cv::Point(-1, -1), 1);
    return cv::countNonZero(opened);
  }
};

// What the loop counts over one run of kFrames; the graph must count the same.
int64_t expected_count() {
  OpenCvLoop loop;
  int64_t total = 0;
  for (int64_t k = 0; k < kFrames; ++k) total += loop.frame(frames()[static_cast<size_t>(k % kDistinctFrames)]);
  return total;
}

// `counted` over every iteration must be `per_run` each time.
void finish(benchmark::State& state, int64_t counted, int64_t per_run) {
  if (counted != per_run * static_cast<int64_t>(state.iterations())) {
    state.SkipWithError(("counted " + std::to_string(counted) + " pixels in " + std::to_string(state.iterations()) +
                         " runs of " + std::to_string(per_run))
                            .c_str());
    return;
  }
  state.counters["ms_per_frame"] = per_unit(static_cast<double>(kFrames));
  state.counters["pixels"] = static_cast<double>(per_run);  // per run: the work that was checked
}

// Args: {graph threads, cv_threads}
void BM_Fovea(benchmark::State& state) {
  cv::setNumThreads(static_cast<int>(state.range(1)));
  const GraphSpec graph = threshold_morph_graph();
  const int64_t per_run = expected_count();
  RunOptions options;
  options.threads = static_cast<int>(state.range(0));
  options.max_frames = kFrames;
  g_counted = 0;
  if (run_graph_iterations(state, bench_registry(), graph, options)) finish(state, g_counted.load(), per_run);
}

// Args: {fresh (0: reuse the output Mats, 1: allocate them per frame), cv_threads}
void BM_OpenCvLoop(benchmark::State& state) {
  cv::setNumThreads(static_cast<int>(state.range(1)));
  const int64_t per_run = expected_count();
  OpenCvLoop loop;
  loop.fresh = state.range(0) != 0;
  int64_t counted = 0;
  for (auto _ : state) {
    for (int64_t k = 0; k < kFrames; ++k) counted += loop.frame(frames()[static_cast<size_t>(k % kDistinctFrames)]);
    benchmark::DoNotOptimize(counted);
  }
  finish(state, counted, per_run);
}

BENCHMARK(BM_Fovea)
    ->ArgNames({"threads", "cv_threads"})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Args({2, 1})
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvLoop)
    ->ArgNames({"fresh", "cv_threads"})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({0, 2})
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fovea::bench

int main(int argc, char** argv) { return fovea::bench::bench_main(argc, argv); }
