// The person's distance in the simulator against ground truth (paper §4.4, figure 29): a person
// in a blue shirt stands 1 to 4 m in front of the B21's stereo pair; sim.camera renders both
// images (sensor noise on), color.ncc_model segments the shirt, track.color_blob finds it in each
// image, and geometry.stereo_distance and geometry.mono_distance estimate the distance. The test
// asserts the stereo error bound (≤ 5 %) and prints the table of docs/person-following.md:
//   build/dev/tests/fovea_hw_tests --gtest_filter='PersonDistance.*'

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "hw/sim/world_registry.hpp"
#include "robot/robot_description.hpp"
#include "tests/hw/hw_test_support.hpp"
#include "tests/support/harness.hpp"

namespace fovea::testing {
namespace {

constexpr double kHeight = 1.75;               // the person
constexpr double kShirt = 0.35 * kHeight;      // torso height in hw/sim/scene.cpp: 0.47 H .. 0.82 H
constexpr double kShirtCentre = 0.645 * kHeight;
constexpr double kHalfDepth = 0.12;            // the torso box is 0.24 m deep
constexpr double kPairX = 0.14;                // stereo pair centre ahead of the base origin (b21.json)
constexpr double kTilt = -0.1;
constexpr int kFrames = 5;

// A lit hall; the person stands facing the robot with the shirt's front `d` metres ahead of the
// stereo pair's centre.
std::string hall(double d) {
  const double x = kPairX + d + kHalfDepth;
  return R"({"fovea_scenario": 1, "name": "distance", "robot": {"description": "../robots/b21.json",
    "start": {"x": 0, "y": 0, "heading": 0}, "ptu": {"pan": 0, "tilt": )" +
         std::to_string(kTilt) + R"(}}, "camera": {"noise": 2, "exposure": 0},
    "world": {"ambient": 0.45, "floor": [140, 135, 130], "ceiling": "white", "ceiling_height": 2.6,
      "wall": {"height": 2.6, "thickness": 0.1, "color": [205, 200, 190]},
      "rooms": [{"name": "hall", "min": [-1, -3], "max": [9, 3], "floor": [140, 135, 130]}],
      "lights": [{"name": "lamp", "pos": [2.5, 0, 2.5], "intensity": 0.7, "range": 4}],
      "persons": [{"name": "p", "shirt": ["blue"], "trousers": "black", "height": )" +
         std::to_string(kHeight) + R"(, "speed": 5, "path": [[)" + std::to_string(x + 1) + R"(, 0], [)" +
         std::to_string(x) + R"(, 0]]}]}})";
}

struct Estimate {
  double truth = 0;           // base origin to the shirt's front (m)
  double stereo = 0, mono = 0;  // means over kFrames frames (m)
  double stereo_err = 0, mono_err = 0;  // mean |error| / truth
  int frames = 0;
};

Estimate measure(double d) {
  const sim::Scenario scenario = scenario_from(hall(d));
  auto world = std::make_shared<sim::World>(scenario);
  sim::register_world("person-distance", world);
  const std::string robot = (source_dir() / "graphs" / "robots" / "b21.json").string();
  NodeHarness cam(hw_registry(), "sim.camera", {{"world", "person-distance"}, {"mode", "stereo"}});
  // Startup region: 12x12 pixels about the shirt's centre in the left image.
  const Eigen::Vector3d centre(kPairX + d, 0, kShirtCentre);
  const Eigen::Vector3d o = base_to_camera(scenario.robot, 0, kTilt, 0).inverse() * centre;
  const int u = static_cast<int>(540 * o.x() / o.z() + 319.5), v = static_cast<int>(540 * o.y() / o.z() + 239.5);
  NodeHarness model(hw_registry(), "color.ncc_model", {{"region", {u - 6, v - 6, 12, 12}}, {"k", 2}});
  NodeHarness track_l(hw_registry(), "track.color_blob"), track_r(hw_registry(), "track.color_blob");
  NodeHarness stereo(hw_registry(), "geometry.stereo_distance", {{"robot", robot}});
  NodeHarness mono(hw_registry(), "geometry.mono_distance", {{"robot", robot}, {"shirt_height", kShirt}});
  PtuState ptu;
  ptu.tilt = kTilt;
  stereo.push("ptu", ptu);
  mono.push("ptu", ptu);

  Estimate e;
  e.truth = kPairX + d;
  for (int i = 0; i < kFrames; ++i) {
    cam.clock().set(1.0 + 0.1 * i);  // the person has reached the last waypoint at t = 0.2 s
    EXPECT_TRUE(cam.step()) << cam.error();
    const Blobs* blobs[2] = {nullptr, nullptr};
    NodeHarness* trackers[2] = {&track_l, &track_r};
    for (int eye = 0; eye < 2; ++eye) {
      // One model for both eyes: built from the left image, applied to the right one as well.
      model.push("image", *cam.out<cv::Mat>(eye == 0 ? "image" : "right"));
      EXPECT_TRUE(model.step()) << model.error();
      trackers[eye]->push("masks", *model.out<Masks>("masks"));
      EXPECT_TRUE(trackers[eye]->step()) << trackers[eye]->error();
      blobs[eye] = trackers[eye]->out<Blobs>("blobs");
    }
    stereo.push("left", *blobs[0]);
    stereo.push("right", *blobs[1]);
    mono.push("blobs", *blobs[0]);
    EXPECT_TRUE(stereo.step() && mono.step()) << stereo.error() << mono.error();
    const Goal* s = stereo.out<Goal>("goal");
    const Goal* m = mono.out<Goal>("goal");
    if (!s || !m) continue;
    e.stereo += s->distance;
    e.mono += m->distance;
    e.stereo_err += std::abs(s->distance - e.truth) / e.truth;
    e.mono_err += std::abs(m->distance - e.truth) / e.truth;
    ++e.frames;
  }
  if (e.frames > 0) {
    e.stereo /= e.frames, e.mono /= e.frames, e.stereo_err /= e.frames, e.mono_err /= e.frames;
  }
  sim::unregister_world("person-distance");
  return e;
}

TEST(PersonDistance, StereoWithinFivePercentFromOneToFourMetres) {
  std::printf("| distance (m) | truth (m) | stereo (m) | stereo error | stereo bias | mono (m) | mono error | mono bias |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (double d = 1.0; d <= 4.0 + 1e-9; d += 0.5) {
    const Estimate e = measure(d);
    ASSERT_EQ(e.frames, kFrames) << "the person was not measured in every frame at " << d << " m";
    std::printf("| %.1f | %.2f | %.3f | %.1f %% | %+.3f | %.3f | %.1f %% | %+.3f |\n", d, e.truth, e.stereo,
                100 * e.stereo_err, e.stereo - e.truth, e.mono, 100 * e.mono_err, e.mono - e.truth);
    EXPECT_LE(e.stereo_err, 0.05) << "at " << d << " m";
    EXPECT_LE(e.mono_err, 0.10) << "at " << d << " m (the true shirt height)";
  }
}

}  // namespace
}  // namespace fovea::testing
