// bench_render — the simulated camera's renderer (hw/sim/renderer.cpp) on one 640×480 frame of each
// shipped scenario, beside two baselines measured in the same run on a frame of the same size:
//
//   BM_MatCopy   cv::Mat::copyTo of a 640×480 BGR8 frame: the cheapest thing a frame can cost.
//   BM_FillLoop  a plain loop writing every pixel of that frame from its row and column: one
//                arithmetic value per byte, the floor for any per-pixel renderer.
//   BM_Render    one eye (left) of scenario S at the time its documentation frame shows, with the
//                scenario's own noise and exposure (motion blur from the base's and PTU's speeds
//                at that instant, as sim.camera computes them).
//   BM_RenderStereo  both eyes of the same instant, as a stereo sim.camera renders them per wave.
//   BM_RenderPanning the left eye while the PTU pans at its top speed (2 rad/s on the B21): over
//                the 20 ms exposure the image moves about 22 pixels, the motion blur's long case.
//
// The scene is built once; an iteration renders only. Arg cv_threads is the cv::setNumThreads()
// in force (the renderer shades row bands with cv::parallel_for_): 1 is the one-core figure.
// Counter s_per_frame is real time per rendered frame (the console prints 4.2m for 4.2 ms).

#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "hw/sim/renderer.hpp"
#include "hw/sim/world.hpp"
#include "tests/bench/bench_support.hpp"

namespace fovea::bench {
namespace {

struct Shot {
  const char* file;
  double t;  // s: the instant docs/simulation.md shows
};
constexpr std::array<Shot, 3> kShots{{{"office.json", 6.0}, {"corridor.json", 7.0}, {"stock.json", 3.0}}};

// One scenario at one instant: the scene, both cameras and their poses now and at the end of the
// exposure, ready to render.
struct Frame {
  std::unique_ptr<sim::World> world;
  sim::Scene scene;
  std::array<std::unique_ptr<sim::CameraModel>, 2> cams;
  std::array<Eigen::Isometry3d, 2> pose, after;
  double exposure = 0, noise = 0;

  explicit Frame(const Shot& shot) {
    auto loaded = sim::load_scenario(std::filesystem::path(FOVEA_SOURCE_DIR) / "graphs" / "scenarios" / shot.file);
    if (!loaded.errors.empty()) throw std::runtime_error(std::string(shot.file) + ": " + format(loaded.errors[0]));
    world = std::make_unique<sim::World>(loaded.scenario);
    const sim::Scenario& s = world->scenario();
    exposure = s.camera.exposure;
    noise = s.camera.noise;
    sim::RobotState r = world->robot_at(shot.t);
    scene = world->scene_at(shot.t);
    // The camera at the end of the exposure if base and PTU keep their speeds.
    BasePose b = r.pose;
    b.heading += b.w * exposure;
    b.x += b.v * exposure * std::cos(r.pose.heading);
    b.y += b.v * exposure * std::sin(r.pose.heading);
    PtuState q = r.ptu;
    q.pan += q.pan_speed * exposure;
    q.tilt += q.tilt_speed * exposure;
    for (int eye = 0; eye < 2; ++eye) {
      cams[static_cast<size_t>(eye)] = std::make_unique<sim::CameraModel>(eye == 0 ? s.robot.left : s.robot.right);
      pose[static_cast<size_t>(eye)] = world->camera_pose(r, eye);
      after[static_cast<size_t>(eye)] = world->camera_pose(b, q, eye);
    }
  }

  sim::RenderSettings settings(int eye, int64_t seq) const {
    sim::RenderSettings rs;
    rs.exposure = exposure;
    rs.noise = noise;
    rs.noise_seed = sim::mix_seed(world->seed(), "cam", seq, eye);
    rs.pose_after_exposure = &after[static_cast<size_t>(eye)];
    return rs;
  }
};

const Frame& frame(int64_t scenario) {
  static const std::array<std::unique_ptr<Frame>, 3> frames = [] {
    std::array<std::unique_ptr<Frame>, 3> f;
    for (size_t i = 0; i < kShots.size(); ++i) f[i] = std::make_unique<Frame>(kShots[i]);
    return f;
  }();
  return *frames.at(static_cast<size_t>(scenario));
}

void per_frame(benchmark::State& state, int frames_per_iteration) {
  state.counters["s_per_frame"] = per_unit(frames_per_iteration);
}

// Args: {cv_threads}
void BM_MatCopy(benchmark::State& state) {
  cv::setNumThreads(static_cast<int>(state.range(0)));
  cv::Mat src(480, 640, CV_8UC3), dst;
  cv::randu(src, 0, 256);
  for (auto _ : state) {
    src.copyTo(dst);
    benchmark::DoNotOptimize(dst.data);
    benchmark::ClobberMemory();
  }
  per_frame(state, 1);
}

void BM_FillLoop(benchmark::State& state) {
  cv::setNumThreads(static_cast<int>(state.range(0)));
  cv::Mat img(480, 640, CV_8UC3);
  int k = 0;
  for (auto _ : state) {
    ++k;
    for (int row = 0; row < img.rows; ++row) {
      auto* out = img.ptr<uint8_t>(row);
      for (int col = 0; col < img.cols * 3; ++col) out[col] = static_cast<uint8_t>(row + col + k);
    }
    benchmark::DoNotOptimize(img.data);
    benchmark::ClobberMemory();
  }
  per_frame(state, 1);
}

// The left eye of scenario range(0); `after` (if given) replaces the camera pose at the end of
// the exposure. Args: {scenario (0 office, 1 corridor, 2 stock), cv_threads}
void render_left(benchmark::State& state, const Eigen::Isometry3d* after) {
  cv::setNumThreads(static_cast<int>(state.range(1)));
  const Frame& f = frame(state.range(0));
  sim::Renderer renderer;
  int64_t seq = 0;
  for (auto _ : state) {
    sim::RenderSettings rs = f.settings(0, seq++);
    if (after) rs.pose_after_exposure = after;
    cv::Mat img = renderer.render(f.scene, *f.cams[0], f.pose[0], rs);
    benchmark::DoNotOptimize(img.data);
  }
  per_frame(state, 1);
  state.SetLabel(kShots.at(static_cast<size_t>(state.range(0))).file);
}

void BM_Render(benchmark::State& state) { render_left(state, nullptr); }

void BM_RenderPanning(benchmark::State& state) {
  const Frame& f = frame(state.range(0));
  // Optical frame: y points down, so a pan to the left turns the camera about −y.
  const double pan = f.world->robot().pan.max_speed * f.exposure;
  const Eigen::Isometry3d after = f.pose[0] * Eigen::AngleAxisd(-pan, Eigen::Vector3d::UnitY());
  render_left(state, &after);
}

void BM_RenderStereo(benchmark::State& state) {
  cv::setNumThreads(static_cast<int>(state.range(1)));
  const Frame& f = frame(state.range(0));
  std::array<sim::Renderer, 2> renderers;
  int64_t seq = 0;
  for (auto _ : state) {
    for (int eye = 0; eye < 2; ++eye) {
      auto e = static_cast<size_t>(eye);
      cv::Mat img = renderers[e].render(f.scene, *f.cams[e], f.pose[e], f.settings(eye, seq));
      benchmark::DoNotOptimize(img.data);
    }
    ++seq;
  }
  per_frame(state, 2);
  state.SetLabel(kShots.at(static_cast<size_t>(state.range(0))).file);
}

// Real time (the renderer's bands may run on OpenCV's workers) beside process CPU time, in ms.
void timed(benchmark::internal::Benchmark* b) {
  b->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_MatCopy)->ArgNames({"cv_threads"})->Arg(1)->Apply(timed);
BENCHMARK(BM_FillLoop)->ArgNames({"cv_threads"})->Arg(1)->Apply(timed);
BENCHMARK(BM_Render)->ArgNames({"scenario", "cv_threads"})->ArgsProduct({{0, 1, 2}, {1}})->Args({0, 2})->Apply(timed);
BENCHMARK(BM_RenderPanning)->ArgNames({"scenario", "cv_threads"})->Args({0, 1})->Apply(timed);
BENCHMARK(BM_RenderStereo)->ArgNames({"scenario", "cv_threads"})->Args({0, 1})->Args({0, 2})->Apply(timed);

}  // namespace
}  // namespace fovea::bench

int main(int argc, char** argv) { return fovea::bench::bench_main(argc, argv); }
