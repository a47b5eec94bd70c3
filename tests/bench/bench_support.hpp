#pragma once
// What the benchmarks share (DESIGN §12): graphs built in code, one timed Runtime::run() per
// benchmark iteration, and a main() whose defaults suit a noisy machine.
//
// Every benchmark here reports the engine beside a baseline measured in the same run; compare
// medians of the same run, never figures from different runs (tests/bench/summarize.py does it).

#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "engine/control_server.hpp"
#include "engine/control_socket.hpp"
#include "engine/graph.hpp"
#include "engine/memory.hpp"
#include "engine/node.hpp"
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

// An edge of graph-file JSON, ["from.port", "to.port"] (a braced pair would become an object).
inline json edge(const std::string& from, const std::string& to) { return json::array({from, to}); }

// A graph given as graph-file JSON, loaded and validated (throws naming every problem).
inline GraphSpec graph_or_throw(const json& graph_json, const Registry& registry) {
  LoadResult r = load_graph_text(graph_json.dump(), "bench.json", std::filesystem::temp_directory_path());
  if (r.ok()) r.errors = validate_graph(r.graph, registry);
  if (r.ok()) return r.graph;
  std::string what = "benchmark graph does not load:";
  for (const auto& d : r.errors) what += "\n  " + format(d);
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

// The q-quantile (0..1) of `samples` by nearest rank; NaN when there are none.
inline double quantile(std::vector<double> samples, double q) {
  if (samples.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(samples.begin(), samples.end());
  auto rank = static_cast<size_t>(std::ceil(q * static_cast<double>(samples.size())));
  return samples[std::clamp<size_t>(rank, 1, samples.size()) - 1];
}

// ---- synthetic 640×480 scenes (bench_threshold_morph, bench_color_threshold, camera_frames) ----

// A vertical gradient from `background` (BGR, brightening downwards), `shapes` filled shapes
// (even: circles, odd: boxes) in colours from `paint`, then Gaussian noise of `noise_sigma`.
// Same recipe, same frames: the seed fixes every draw.
struct SceneRecipe {
  uint64_t seed = 20240917;
  cv::Scalar background{40, 50, 60};
  int shapes = 12;
  int min_extent = 10, max_radius = 60, max_width = 120, max_height = 90;  // pixels
  double noise_sigma = 12;
  std::function<cv::Scalar(cv::RNG&)> paint;  // empty: uniform over BGR
};

inline std::vector<cv::Mat> synthetic_scenes(const SceneRecipe& recipe, int count) {
  cv::RNG rng(recipe.seed);
  std::vector<cv::Mat> out;
  for (int f = 0; f < count; ++f) {
    cv::Mat frame(480, 640, CV_8UC3);
    const cv::Scalar& b = recipe.background;
    for (int y = 0; y < frame.rows; ++y) frame.row(y).setTo(cv::Scalar(b[0] + y / 12, b[1] + y / 16, b[2] + y / 10));
    for (int s = 0; s < recipe.shapes; ++s) {
      const cv::Point c(rng.uniform(0, 640), rng.uniform(0, 480));
      const cv::Scalar colour =
          recipe.paint ? recipe.paint(rng) : cv::Scalar(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256));
      if (s % 2 == 0) {
        cv::circle(frame, c, rng.uniform(recipe.min_extent, recipe.max_radius), colour, cv::FILLED);
      } else {
        const int w = rng.uniform(recipe.min_extent, recipe.max_width);
        cv::rectangle(frame, cv::Rect(c.x, c.y, w, rng.uniform(recipe.min_extent, recipe.max_height)), colour,
                      cv::FILLED);
      }
    }
    cv::Mat noisy, noise(frame.size(), CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, recipe.noise_sigma);
    frame.convertTo(noisy, CV_16SC3);
    noisy += noise;
    noisy.convertTo(frame, CV_8UC3);
    out.push_back(frame);
  }
  return out;
}

// bench.frames — a file source cycling over the frames `MemoryFrames::frames` points at (shares
// them, copies nothing). Set the pointer before building a graph; one set of frames per benchmark.
class MemoryFrames final : public Node {
 public:
  static inline const std::vector<cv::Mat>* frames = nullptr;
  static constexpr Out<cv::Mat> kImage{0};
  static NodeSpec spec() {
    return SpecBuilder("bench.frames", "Cycles over synthetic 640×480 BGR frames held in memory.")
        .source(SourceKind::file)
        .output(kImage, "image", "BGR8 frame");
  }
  void process(Context& ctx) override {
    ctx.out(kImage, (*frames)[static_cast<size_t>(ctx.wave().seq) % frames->size()]);
  }
};

// ---- 640×480 camera frames held in memory (bench_rewire, bench_control) ----

// The 71 frames of MOT15 TUD-Campus (640×480, 25 Hz, ../shared/data, see its README), decoded
// once. FOVEA_SHARED_DATA names another data folder. Without the file: synthetic 640×480 scenes
// (synthetic_scenes), so the benchmarks still run; `real` says which.
struct CameraFrames {
  std::vector<cv::Mat> frames;
  bool real = false;
};

inline const CameraFrames& camera_frames() {
  static const CameraFrames all = [] {
    CameraFrames out;
    std::filesystem::path dir;
    if (const char* env = std::getenv("FOVEA_SHARED_DATA")) dir = env;
#ifdef FOVEA_SHARED_DATA_DIR
    else dir = FOVEA_SHARED_DATA_DIR;
#endif
    cv::VideoCapture video;
    if (!dir.empty() && std::filesystem::exists(dir / "mot15/TUD-Campus/TUD-Campus.mp4"))
      video.open((dir / "mot15/TUD-Campus/TUD-Campus.mp4").string());
    for (cv::Mat f; video.isOpened() && video.read(f);)
      if (f.cols == 640 && f.rows == 480 && f.type() == CV_8UC3) out.frames.push_back(f.clone());
    out.real = !out.frames.empty();
    if (!out.real) out.frames = synthetic_scenes(SceneRecipe{}, 8);
    return out;
  }();
  return all;
}

// bench.camera — a file source cycling over camera_frames() (shares them, copies nothing), at
// full speed (period 0: the next frame as soon as a wave slot frees) or paced like a camera.
class LoopingCamera final : public Node {
 public:
  static constexpr Out<cv::Mat> kImage{0};
  static NodeSpec spec() {
    return SpecBuilder("bench.camera", "Cycles over 640×480 BGR camera frames held in memory.")
        .source(SourceKind::file)
        .output(kImage, "image", "BGR8 frame")
        .number("period", 0, 0, 10, "seconds between frames; 0: as fast as the graph takes them");
  }
  void configure(const Params& p) override { period_ = p.get<double>("period"); }
  double period() const override { return period_; }
  void process(Context& ctx) override {
    const auto& frames = camera_frames().frames;
    ctx.out(kImage, frames[static_cast<size_t>(ctx.wave().seq) % frames.size()]);
  }

 private:
  double period_ = 0;
};

// A ControlServer on a running Runtime behind a private Unix socket (ControlSocket's default path,
// a new 0700 directory), its poll loop on a thread of its own: as `fovea serve` runs them.
class ServedSocket {
 public:
  ServedSocket(Runtime& runtime, const Registry& registry) : server_(runtime, registry, options()), socket_(server_) {
    path_ = socket_.listen_unix();
    loop_ = std::thread([this] { socket_.run(); });
  }
  ~ServedSocket() {
    socket_.stop();
    loop_.join();
  }
  ServedSocket(const ServedSocket&) = delete;
  ServedSocket& operator=(const ServedSocket&) = delete;
  control::ControlServer& server() { return server_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  static control::ServerOptions options() {
    control::ServerOptions o;
    o.base_dir = std::filesystem::temp_directory_path();
    return o;
  }
  control::ControlServer server_;
  control::ControlSocket socket_;
  std::filesystem::path path_;
  std::thread loop_;
};

// main(): repetitions with medians, interleaved at random so that a burst of load on the shared
// machine hits the engine and its baseline alike. Flags on the command line come later in argv,
// so they override these defaults (Google Benchmark keeps the last value of a flag).
inline int bench_main(int argc, char** argv) {
  keep_freed_memory();  // as `fovea` does (engine/memory.hpp): engine and baselines alike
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
