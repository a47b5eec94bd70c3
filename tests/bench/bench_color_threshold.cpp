// bench_color_threshold — color.threshold's per-pixel test and the segmentation part of the
// search graph (color.threshold → blob.extract), each beside same-run baselines.
//
// Bandwidth (bytes of the 640×480 BGR frame per second, bytes_per_second):
//   BM_Copy         Mat::copyTo of the frame into a preallocated Mat (the memory-bandwidth baseline)
//   BM_Memcpy       std::memcpy of the same bytes
//   BM_Threshold/path:N  threshold_colors, 4 colours (red, green, blue, yellow), by path: 0 the
//                   scalar reference, 1 the baseline vector width (SSE2), 2 AVX2, 3 AVX-512BW,
//                   4 AVX-512BW loading with VBMI byte permutes
//   BM_ThresholdOne/color:K  one colour of the table alone (K in name order, the name in the
//                   label), one mask, the widest path
//   BM_ThresholdFloor/path:N  the vector paths with 4 tests that have no bound: the kernel's
//                   fixed work (load, deinterleave, widen, sums, pack, 4 stores)
//   BM_InRange      cv::inRange, 4 RGB boxes on the same frame (OpenCV's own per-pixel test)
// Segmentation (ms_per_frame, cv::setNumThreads(1) and one graph thread, 64 frames per run):
//   BM_SegmentGraph  bench.frames → color.threshold (4 colours) → blob.extract (min_size 20,
//                    max_blobs 20) → bench.count_blobs, through the runtime
//   BM_SegmentDirect the two operators' functions called in a loop (threshold_colors,
//                    extract_blobs): the nodes' work without the engine
//   BM_SegmentLoop   the same work by hand: threshold_colors, then per mask
//                    connectedComponentsWithStats and cv::moments (binaryImage) of each kept
//                    component's pixels in its box, the 20 largest over all masks
//   BM_SegmentLabelsOnly  threshold_colors + connectedComponentsWithStats of each mask
// Both count blobs and add up their sizes; the run fails if they disagree.
// Labelling alone (ms_per_frame = the 4 masks of a frame, thresholded beforehand):
//   BM_MaskLabels/algorithm:A/stats:S  OpenCV's connectedComponents (S = 0) or ...WithStats (1)
//                   with algorithm A (-1 default = Spaghetti, 1 BBDT, 2 Spaghetti, 3 SAUF)
//   BM_MaskRuns/connectivity:C  blob.extract's run-based labelling with its moment sums

#include <cstring>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <atomic>
#include <string>
#include <vector>

#include "engine/registry.hpp"
#include "engine/runtime.hpp"
#include "operators/blob/extract.hpp"
#include "operators/blob/run_components.hpp"
#include "operators/color/threshold.hpp"
#include "operators/register.hpp"
#include "tests/bench/bench_support.hpp"

namespace fovea::bench {
namespace {

constexpr int kDistinctFrames = 8;
constexpr int64_t kFrames = 64;
constexpr int kMinSize = 20, kMaxBlobs = 20;
const std::vector<std::string> kColors{"red", "green", "blue", "yellow"};
const std::string kTable = FOVEA_SOURCE_DIR "/graphs/models/colors.json";

// Scenes of balls and boxes in the simulator's colours (and distractors) on a grey-beige
// gradient, with Gaussian noise (σ = 8): specks and fragments for the size filter.
const std::vector<cv::Mat>& frames() {
  static const std::vector<cv::Mat> all = [] {
    SceneRecipe r;
    r.seed = 6;
    r.background = {150, 160, 170};
    r.shapes = 24;
    r.min_extent = 6;
    r.max_radius = 50;
    r.max_width = 90;
    r.max_height = 70;
    r.noise_sigma = 8;
    r.paint = [](cv::RNG& rng) {
      static const cv::Scalar kPaint[] = {{30, 30, 210},  {60, 170, 40},   {200, 70, 35},  {40, 210, 235},
                                          {30, 130, 240}, {185, 210, 220}, {128, 128, 128}};
      const cv::Scalar base = kPaint[rng.uniform(0, 7)];
      return cv::Scalar(base * rng.uniform(0.6, 1.1));
    };
    return synthetic_scenes(r, kDistinctFrames);
  }();
  return all;
}

std::vector<ops::ColorTest> tests(const std::vector<std::string>& colors = kColors) {
  ColorTable table;
  if (!load_color_table(kTable, table).empty()) throw std::runtime_error("cannot load " + kTable);
  Diagnostics errors;
  std::vector<ops::ColorTest> out;
  for (const auto& r : select_colors(table, colors, "colors", errors)) out.push_back(ops::compile_color(r));
  return out;
}

constexpr int64_t kFrameBytes = 640 * 480 * 3;

void BM_Copy(benchmark::State& state) {
  cv::Mat dst(480, 640, CV_8UC3);
  int64_t k = 0;
  for (auto _ : state) {
    frames()[static_cast<size_t>(k++ % kDistinctFrames)].copyTo(dst);
    benchmark::DoNotOptimize(dst.data);
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * kFrameBytes);
}

void BM_Memcpy(benchmark::State& state) {
  std::vector<uint8_t> dst(kFrameBytes);
  int64_t k = 0;
  for (auto _ : state) {
    std::memcpy(dst.data(), frames()[static_cast<size_t>(k++ % kDistinctFrames)].data, kFrameBytes);
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * kFrameBytes);
}

// Arg: the path (ops::ThresholdPath: 0 scalar reference, 1 baseline vector width = SSE2, 2 AVX2,
// 3 AVX-512BW, 4 AVX-512 VBMI); only the paths this processor runs are registered.
void run_threshold(benchmark::State& state, const std::vector<ops::ColorTest>& t, ops::ThresholdPath path) {
  std::vector<cv::Mat> masks;
  int64_t k = 0;
  for (auto _ : state) {
    ops::threshold_colors(frames()[static_cast<size_t>(k++ % kDistinctFrames)], t, masks, path);
    benchmark::DoNotOptimize(masks[0].data);
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * kFrameBytes);
}

ops::ThresholdPath path_arg(benchmark::State& state) {
  const auto path = static_cast<ops::ThresholdPath>(state.range(0));
  state.SetLabel(ops::path_name(path));
  return path;
}

void BM_Threshold(benchmark::State& state) { run_threshold(state, tests(), path_arg(state)); }

// One colour, one mask, on the widest path: the per-pixel test of each colour of the table alone
// against the copy of the same frame. Arg: the colour's index in the table's name order.
const std::vector<std::string>& table_colors() {
  static const std::vector<std::string> names = [] {
    ColorTable table;
    if (!load_color_table(kTable, table).empty()) throw std::runtime_error("cannot load " + kTable);
    std::vector<std::string> out;
    for (const auto& rule : table.colors) out.push_back(rule.name);
    return out;
  }();
  return names;
}

void BM_ThresholdOne(benchmark::State& state) {
  const std::string& name = table_colors().at(static_cast<size_t>(state.range(0)));
  const ops::ThresholdPath best = ops::threshold_paths().back();
  state.SetLabel(name + " " + ops::path_name(best));
  run_threshold(state, tests({name}), best);
}

// The kernel's fixed work with 4 tests that have no bound at all (every pixel passes): loading and
// deinterleaving the frame, widening, S, S − R, S − G, packing and storing 4 masks. What the
// per-pixel tests add is BM_Threshold minus this; the bandwidth target is measured against BM_Copy.
void BM_ThresholdFloor(benchmark::State& state) {
  run_threshold(state, std::vector<ops::ColorTest>(4), path_arg(state));
}

void BM_InRange(benchmark::State& state) {
  const cv::Scalar lo[] = {{0, 0, 120}, {0, 100, 0}, {120, 0, 0}, {0, 140, 140}};
  const cv::Scalar hi[] = {{90, 90, 255}, {120, 255, 110}, {255, 140, 100}, {110, 255, 255}};
  std::vector<cv::Mat> masks(4);
  int64_t k = 0;
  for (auto _ : state) {
    const cv::Mat& f = frames()[static_cast<size_t>(k++ % kDistinctFrames)];
    for (int c = 0; c < 4; ++c) cv::inRange(f, lo[c], hi[c], masks[static_cast<size_t>(c)]);
    benchmark::DoNotOptimize(masks[0].data);
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * kFrameBytes);
}

// ---- segmentation: graph beside a hand-written loop ----

std::atomic<int64_t> g_blobs{0}, g_pixels{0};

class CountBlobs final : public Node {
 public:
  static constexpr In<Blobs> kIn{0};
  static NodeSpec spec() {
    return SpecBuilder("bench.count_blobs", "Counts blobs and adds up their sizes.")
        .input(kIn, "blobs", InputMode::trigger, "blobs");
  }
  void process(Context& ctx) override {
    const Blobs& b = *ctx.in(kIn);
    g_blobs.fetch_add(static_cast<int64_t>(b.size()), std::memory_order_relaxed);
    int64_t px = 0;
    for (const auto& x : b) px += static_cast<int64_t>(x.size);
    g_pixels.fetch_add(px, std::memory_order_relaxed);
  }
};

const Registry& bench_registry() {
  static const Registry registry = [] {
    MemoryFrames::frames = &frames();
    Registry r;
    register_builtin_operators(r);
    r.add<MemoryFrames>();
    r.add<CountBlobs>();
    return r;
  }();
  return registry;
}

GraphSpec segment_graph() {
  GraphSpec g;
  g.name = "segment";
  add_node(g, "frames", "bench.frames");
  add_node(g, "seg", "color.threshold", {{"colors", kColors}, {"table", kTable}});
  add_node(g, "blobs", "blob.extract", {{"min_size", kMinSize}, {"max_blobs", kMaxBlobs}});
  add_node(g, "count", "bench.count_blobs");
  add_edge(g, "frames.image", "seg.image");
  add_edge(g, "seg.masks", "blobs.masks");
  add_edge(g, "blobs.blobs", "count.blobs");
  validate_or_throw(g, bench_registry());
  return g;
}

struct LoopBlob {
  double size, cx, cy, mu20, mu11, mu02;
  cv::Rect box;
};

// The hand-written loop: the same threshold code, then OpenCV's labelling and moments.
struct SegmentLoop {
  std::vector<ops::ColorTest> t = tests();
  std::vector<cv::Mat> masks;
  cv::Mat labels, stats, centroids;
  std::vector<LoopBlob> blobs;
  void frame(const cv::Mat& bgr, int64_t& count, int64_t& pixels) {
    ops::threshold_colors(bgr, t, masks);
    blobs.clear();
    for (const auto& m : masks) {
      const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
      for (int l = 1; l < n; ++l) {
        const int area = stats.at<int>(l, cv::CC_STAT_AREA);
        if (area < kMinSize) continue;
        const cv::Rect box(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP),
                           stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
        const cv::Moments mo = cv::moments(labels(box) == l, true);
        blobs.push_back({mo.m00, mo.m10 / mo.m00 + box.x, mo.m01 / mo.m00 + box.y, mo.mu20 / mo.m00, mo.mu11 / mo.m00,
                         mo.mu02 / mo.m00, box});
      }
    }
    const size_t keep = std::min<size_t>(blobs.size(), kMaxBlobs);
    std::partial_sort(blobs.begin(), blobs.begin() + static_cast<long>(keep), blobs.end(),
                      [](const LoopBlob& a, const LoopBlob& b) { return a.size > b.size; });
    count += static_cast<int64_t>(keep);
    for (size_t i = 0; i < keep; ++i) pixels += static_cast<int64_t>(blobs[i].size);
  }
};

void expected(int64_t& count, int64_t& pixels) {
  SegmentLoop loop;
  count = pixels = 0;
  for (int64_t k = 0; k < kFrames; ++k) loop.frame(frames()[static_cast<size_t>(k % kDistinctFrames)], count, pixels);
}

void finish(benchmark::State& state, int64_t count, int64_t pixels) {
  int64_t c = 0, p = 0;
  expected(c, p);
  const auto runs = static_cast<int64_t>(state.iterations());
  if (count != c * runs || pixels != p * runs) {
    state.SkipWithError(("counted " + std::to_string(count) + " blobs / " + std::to_string(pixels) + " pixels in " +
                         std::to_string(runs) + " runs of " + std::to_string(c) + " / " + std::to_string(p))
                            .c_str());
    return;
  }
  state.counters["ms_per_frame"] = per_unit(static_cast<double>(kFrames));
  state.counters["blobs_per_frame"] = static_cast<double>(c) / kFrames;
}

void BM_SegmentGraph(benchmark::State& state) {
  cv::setNumThreads(1);
  const GraphSpec graph = segment_graph();
  RunOptions options;
  options.threads = 1;
  options.max_frames = kFrames;
  g_blobs = g_pixels = 0;
  if (run_graph_iterations(state, bench_registry(), graph, options)) finish(state, g_blobs, g_pixels);
}

void BM_SegmentLoop(benchmark::State& state) {
  cv::setNumThreads(1);
  SegmentLoop loop;
  int64_t count = 0, pixels = 0;
  for (auto _ : state) {
    for (int64_t k = 0; k < kFrames; ++k) loop.frame(frames()[static_cast<size_t>(k % kDistinctFrames)], count, pixels);
    benchmark::DoNotOptimize(count);
  }
  finish(state, count, pixels);
}

void BM_SegmentDirect(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto t = tests();
  ops::BlobLimits limits;
  limits.min_size = kMinSize, limits.max_blobs = kMaxBlobs;
  limits.cover_cols = 4;  // the node's default: side_cover, as in the graph
  std::vector<cv::Mat> masks;
  int64_t count = 0, pixels = 0;
  for (auto _ : state) {
    for (int64_t k = 0; k < kFrames; ++k) {
      ops::threshold_colors(frames()[static_cast<size_t>(k % kDistinctFrames)], t, masks);
      Masks named;
      for (size_t c = 0; c < masks.size(); ++c) named.push_back({kColors[c], masks[c]});
      const Blobs b = ops::extract_blobs(named, limits);
      count += static_cast<int64_t>(b.size());
      for (const auto& x : b) pixels += static_cast<int64_t>(x.size);
    }
    benchmark::DoNotOptimize(count);
  }
  finish(state, count, pixels);
}

// Where the time goes: threshold_colors plus connectedComponentsWithStats of each mask, no moments.
void BM_SegmentLabelsOnly(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto t = tests();
  std::vector<cv::Mat> masks;
  cv::Mat labels, stats, centroids;
  int64_t n = 0;
  for (auto _ : state) {
    for (int64_t k = 0; k < kFrames; ++k) {
      ops::threshold_colors(frames()[static_cast<size_t>(k % kDistinctFrames)], t, masks);
      for (const auto& m : masks) n += cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
    }
    benchmark::DoNotOptimize(n);
  }
  state.counters["ms_per_frame"] = per_unit(static_cast<double>(kFrames));
}

// ---- labelling alone, on the 4 masks of each frame (thresholded once, outside the timing) ----

const std::vector<cv::Mat>& frame_masks() {
  static const std::vector<cv::Mat> all = [] {
    std::vector<cv::Mat> out, masks;
    const auto t = tests();
    for (const auto& f : frames()) {
      ops::threshold_colors(f, t, masks);
      for (const auto& m : masks) out.push_back(m.clone());
    }
    return out;
  }();
  return all;
}

// OpenCV's labelling of each mask. Args: algorithm (cv::ConnectedComponentsAlgorithmsTypes:
// -1 default, 1 Grana = BBDT, 2 Bolelli = Spaghetti, 3 SAUF = Wu), stats (0 labels only, 1 with
// stats). Counter: components per frame (4 masks).
void BM_MaskLabels(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto algorithm = static_cast<int>(state.range(0));
  const bool with_stats = state.range(1) != 0;
  cv::Mat labels, stats, centroids;
  int64_t n = 0;
  for (auto _ : state)
    for (const auto& m : frame_masks())
      n += with_stats ? cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S, algorithm) - 1
                      : cv::connectedComponents(m, labels, 8, CV_32S, algorithm) - 1;
  state.counters["ms_per_frame"] = per_unit(static_cast<double>(kDistinctFrames));
  state.counters["components_per_frame"] =
      static_cast<double>(n) / static_cast<double>(state.iterations()) / kDistinctFrames;
}

// blob.extract's run-based labelling of the same masks, moment sums included.
void BM_MaskRuns(benchmark::State& state) {
  std::vector<ops::RunComponent> components;
  int64_t n = 0;
  for (auto _ : state)
    for (const auto& m : frame_masks()) {
      ops::run_components(m, static_cast<int>(state.range(0)), components);
      n += static_cast<int64_t>(components.size());
    }
  state.counters["ms_per_frame"] = per_unit(static_cast<double>(kDistinctFrames));
  state.counters["components_per_frame"] =
      static_cast<double>(n) / static_cast<double>(state.iterations()) / kDistinctFrames;
}

BENCHMARK(BM_Copy);
BENCHMARK(BM_Memcpy);
void vector_paths(benchmark::internal::Benchmark* b) {
  for (const auto p : ops::threshold_paths()) b->Arg(static_cast<int64_t>(p));
}
BENCHMARK(BM_Threshold)->ArgName("path")->Apply(vector_paths);
BENCHMARK(BM_ThresholdOne)->ArgName("color")->DenseRange(0, 12);  // the 13 colours of colors.json
BENCHMARK(BM_ThresholdFloor)->ArgName("path")->Apply([](benchmark::internal::Benchmark* b) {
  for (const auto p : ops::threshold_paths())
    if (p != ops::ThresholdPath::scalar) b->Arg(static_cast<int64_t>(p));
});
BENCHMARK(BM_InRange);
BENCHMARK(BM_SegmentGraph)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SegmentLabelsOnly)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SegmentDirect)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SegmentLoop)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MaskLabels)
    ->ArgNames({"algorithm", "stats"})
    ->ArgsProduct({{-1, 1, 2, 3}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MaskRuns)->ArgName("connectivity")->Arg(8)->Arg(4)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fovea::bench

int main(int argc, char** argv) { return fovea::bench::bench_main(argc, argv); }
