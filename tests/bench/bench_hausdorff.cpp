// bench_hausdorff — the contour tracker (edge.canny → track.hausdorff, paper §4.2) on 640×480
// camera frames, single-threaded, beside OpenCV's Canny + distance transform of the full frame in
// the same run (the classic way to get a Hausdorff distance image).
//
//   BM_ContourGraph/full   engine graph: bench.camera → edge.canny (whole frame) → track.hausdorff
//   BM_ContourLoop/roi     the same operators' work by direct calls, Canny only on the person's
//                          box grown by 16 px (the combination of fig. 12: colour gives the box)
//   BM_HausdorffSearch     translation search + model update alone, on precomputed edges
//   BM_CombinedGraph       engine graph graphs/behaviours/track_person_combined.json (colour
//                          histogram + mean-shift → person mask → Canny on the mask's box →
//                          track.hausdorff with the masked update; paper fig. 12), its camera
//                          replaced by bench.camera; ${region} the person's box, ${torso} its
//                          shirt part as `fovea eval-track` sets them
//   BM_CannyDistanceTransform   baseline: cvtColor + Canny + distanceTransform(DIST_L2, 3×3) on
//                          the full frame, per frame
//
// Frames: MOT15 TUD-Campus (bench_support.hpp camera_frames()); the person is its track 1, whose
// first box is (399, 182, 121, 229). cv::setNumThreads(1) throughout. Counter: ms_per_frame.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/graph.hpp"
#include "engine/registry.hpp"
#include "engine/runtime.hpp"
#include "operators/edge/canny.hpp"
#include "operators/register.hpp"
#include "operators/track/hausdorff.hpp"
#include "tests/bench/bench_support.hpp"

namespace fovea::bench {
namespace {

constexpr int64_t kFrames = 70;  // one pass over TUD-Campus after the startup frame
const cv::Rect kPerson(399, 182, 121, 229);

const Registry& registry() {
  static const Registry r = [] {
    Registry reg;
    register_builtin_operators(reg);
    reg.add<LoopingCamera>();
    return reg;
  }();
  return r;
}

void BM_ContourGraph(benchmark::State& state) {
  cv::setNumThreads(1);
  const json g = {
      {"fovea", 1},
      {"nodes",
       {{"cam", {{"type", "bench.camera"}}},
        {"edges", {{"type", "edge.canny"}}},
        {"tracker",
         {{"type", "track.hausdorff"},
          {"params", {{"region", {kPerson.x, kPerson.y, kPerson.width, kPerson.height}}}}}}}},
      {"edges", json::array({edge("cam.image", "edges.image"), edge("edges.edges", "tracker.edges")})}};
  GraphSpec graph = graph_or_throw(g, registry());
  RunOptions opt;
  opt.deterministic = true;
  opt.threads = 1;
  opt.max_frames = kFrames;
  run_graph_iterations(state, registry(), graph, opt);
  state.counters["ms_per_frame"] = per_unit(static_cast<double>(kFrames) / 1000.0);
  state.SetLabel(camera_frames().real ? "TUD-Campus" : "synthetic");
}

void BM_CombinedGraph(benchmark::State& state) {
  cv::setNumThreads(1);
  LoadOptions lo;
  lo.args["region"] = json::array({kPerson.x, kPerson.y, kPerson.width, kPerson.height});
  // tools/eval_track.cpp torso_of(): the middle half of the width, 18 % to 48 % of the height.
  lo.args["torso"] = json::array({kPerson.x + kPerson.width / 4, kPerson.y + kPerson.height * 18 / 100,
                                  kPerson.width / 2, kPerson.height * 30 / 100});
  LoadResult r = load_graph_file(std::filesystem::path(FOVEA_SOURCE_DIR) / "graphs/behaviours/track_person_combined.json", lo);
  if (r.ok()) {
    auto& cam = r.graph.nodes.at("camera");
    cam.type = "bench.camera";
    cam.params = json::object();
    cam.param_origin.clear();
    r.errors = validate_graph(r.graph, registry());
  }
  if (!r.ok()) {
    std::string what = "track_person_combined.json does not load:";
    for (const auto& d : r.errors) what += "\n  " + format(d);
    throw std::logic_error(what);
  }
  RunOptions opt;
  opt.deterministic = true;
  opt.threads = 1;
  opt.max_frames = kFrames;
  run_graph_iterations(state, registry(), r.graph, opt);
  state.counters["ms_per_frame"] = per_unit(static_cast<double>(kFrames) / 1000.0);
  state.SetLabel(camera_frames().real ? "TUD-Campus" : "synthetic");
}

std::vector<cv::Point> startup_model(const cv::Mat& edges) {
  std::vector<cv::Point> pts;
  cv::findNonZero(edges(kPerson), pts);
  for (auto& p : pts) p += kPerson.tl();
  return pts;
}

cv::Mat canny_in(const cv::Mat& frame, const cv::Rect& region) {
  cv::Mat grey, e, edges = cv::Mat::zeros(frame.size(), CV_8UC1);
  cv::cvtColor(frame(region), grey, cv::COLOR_BGR2GRAY);
  cv::Canny(grey, e, 50, 150);
  e.copyTo(edges(region));
  return edges;
}

// One tracking step as track.hausdorff takes it (search ±16 px, K = 0.8, max distance 4, δ = 2,
// at most 800 model points); returns the matched model's box, or `box` unchanged without a match.
cv::Rect track_step(std::vector<cv::Point>& model, const cv::Mat& edges, const cv::Rect& box) {
  const auto m = ops::best_translation(model, edges, ops::spiral_translations({0, 0}, 16), 0.8, 4);
  if (!m) return box;
  for (auto& p : model) p += m->translation;
  const cv::Rect matched = cv::boundingRect(model);
  auto next = ops::edge_points_near(model, edges, nullptr, 2);
  if (next.size() >= 20) model = ops::thin_out(std::move(next), 800);
  return matched;
}

void BM_ContourLoop(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto& frames = camera_frames().frames;
  const cv::Rect all(0, 0, 640, 480);
  size_t points = 0;
  for (auto _ : state) {
    std::vector<cv::Point> model = ops::thin_out(startup_model(canny_in(frames[0], all)), 800);
    cv::Rect box = kPerson;
    for (int64_t i = 1; i <= kFrames; ++i) {
      const cv::Mat& f = frames[static_cast<size_t>(i) % frames.size()];
      // edge.canny's roi: the last box grown by 16 px plus the 16 px search reach.
      box = track_step(model, canny_in(f, cv::Rect(box.x - 32, box.y - 32, box.width + 64, box.height + 64) & all), box);
      points += model.size();
    }
  }
  benchmark::DoNotOptimize(points);
  state.counters["ms_per_frame"] = per_unit(static_cast<double>(kFrames) / 1000.0);
}

void BM_HausdorffSearch(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto& frames = camera_frames().frames;
  const cv::Rect all(0, 0, 640, 480);
  std::vector<cv::Mat> edges;
  for (const auto& f : frames) edges.push_back(canny_in(f, all));
  size_t points = 0;
  for (auto _ : state) {
    std::vector<cv::Point> model = ops::thin_out(startup_model(edges[0]), 800);
    cv::Rect box = kPerson;
    for (int64_t i = 1; i <= kFrames; ++i) {
      box = track_step(model, edges[static_cast<size_t>(i) % edges.size()], box);
      points += model.size();
    }
  }
  benchmark::DoNotOptimize(points);
  state.counters["ms_per_frame"] = per_unit(static_cast<double>(kFrames) / 1000.0);
}

void BM_CannyDistanceTransform(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto& frames = camera_frames().frames;
  double sum = 0;
  for (auto _ : state) {
    for (int64_t i = 1; i <= kFrames; ++i) {
      cv::Mat grey, edges, dist;
      cv::cvtColor(frames[static_cast<size_t>(i) % frames.size()], grey, cv::COLOR_BGR2GRAY);
      cv::Canny(grey, edges, 50, 150);
      cv::distanceTransform(edges == 0, dist, cv::DIST_L2, 3);
      sum += dist.at<float>(240, 320);
    }
  }
  benchmark::DoNotOptimize(sum);
  state.counters["ms_per_frame"] = per_unit(static_cast<double>(kFrames) / 1000.0);
}

BENCHMARK(BM_ContourGraph)->Name("BM_ContourGraph/full")->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CombinedGraph)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ContourLoop)->Name("BM_ContourLoop/roi")->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HausdorffSearch)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CannyDistanceTransform)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fovea::bench

int main(int argc, char** argv) { return fovea::bench::bench_main(argc, argv); }
