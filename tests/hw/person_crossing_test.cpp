// Two persons in the same blue shirt cross in front of the robot (paper §4.3): the tracked one (A,
// tall, farther) walks left to right in the image, the other (B, short, nearer) right to left
// and passes in front of A. Colour alone (histogram backprojection + mean-shift, §4.1.2) follows
// whichever shirt fills its window and ends on B; the combined tracker (colour region + contour,
// fig. 12) keeps A by its outline. The nodes are wired as harnesses (not the shipped
// graphs/behaviours/track_person_combined.json, which feeds the mask from one mean-shift blob and
// cannot recover once colour has swapped; here every colour blob feeds it, so the outline decides):
//   camera → color.ncc_model → blob.extract → track.person_mask ─mask─► track.hausdorff
//   camera → edge.canny ────────────────────────────────────────edges─┘
//   build/dev/tests/fovea_hw_tests --gtest_filter='PersonCrossing.*'

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <gtest/gtest.h>

#include "hw/sim/world_registry.hpp"
#include "robot/robot_description.hpp"
#include "tests/hw/hw_test_support.hpp"
#include "tests/support/harness.hpp"

namespace fovea::testing {
namespace {

constexpr double kTilt = -0.05;
constexpr double kTallA = 1.9, kShortB = 1.55;
constexpr double kDepthA = 5.0, kDepthB = 3.4;
constexpr int kFrames = 36;  // 0.1 s apart: they meet at t = 1.8 s
constexpr double kDt = 0.1;

std::string crossing() {
  return R"({"fovea_scenario": 1, "name": "crossing", "robot": {"description": "../robots/b21.json",
    "start": {"x": 0, "y": 0, "heading": 0}, "ptu": {"pan": 0, "tilt": -0.05}}, "camera": {"noise": 2, "exposure": 0},
    "world": {"ambient": 0.45, "floor": [140, 135, 130], "ceiling": "white", "ceiling_height": 2.6,
      "wall": {"height": 2.6, "thickness": 0.1, "color": [205, 200, 190]},
      "rooms": [{"name": "hall", "min": [-1, -4], "max": [9, 4], "floor": [140, 135, 130]}],
      "lights": [{"name": "lamp", "pos": [3, 0, 2.5], "intensity": 0.7, "range": 5}],
      "persons": [
        {"name": "A", "shirt": ["blue"], "trousers": "black", "height": 1.9, "speed": 1.0,
         "path": [[5.0, 1.8], [5.0, -2.0]]},
        {"name": "B", "shirt": ["blue"], "trousers": "black", "height": 1.55, "speed": 1.0,
         "path": [[3.4, -1.8], [3.4, 2.0]]}]}})";
}

// The pixel of a world point (x, y, z) in the left camera.
cv::Point2d pixel(const sim::Scenario& s, double x, double y, double z) {
  const Eigen::Vector3d o = base_to_camera(s.robot, 0, kTilt, 0).inverse() * Eigen::Vector3d(x, y, z);
  return {540 * o.x() / o.z() + 319.5, 540 * o.y() / o.z() + 239.5};
}

struct Crossing {
  std::vector<double> colour_x, combined_x;  // per frame, -1 when nothing reported
  double a_end = 0, b_end = 0;               // image x of A and B at the last frame
};

// An output or a person the run needs: a step that failed (already reported) or a missing
// person throws, which fails the test instead of dereferencing nothing.
template <class T>
const T& need(const T* value, const char* what) {
  if (!value) throw std::runtime_error(std::string("no ") + what);
  return *value;
}

Crossing run() {
  const sim::Scenario scenario = scenario_from(crossing());
  auto world = std::make_shared<sim::World>(scenario);
  sim::register_world("person-crossing", world);
  const auto& reg = hw_registry();
  NodeHarness cam(reg, "sim.camera", {{"world", "person-crossing"}});
  // Startup: A's shirt centre (a 12 × 12 region) and A's whole body for the contour model.
  const cv::Point2d shirt = pixel(scenario, kDepthA, 1.8, 0.645 * kTallA);
  const cv::Point2d head = pixel(scenario, kDepthA, 1.8, kTallA), feet = pixel(scenario, kDepthA, 1.8, 0);
  const int half_w = static_cast<int>(540 * 0.3 / kDepthA);
  const json torso = {int(shirt.x) - 6, int(shirt.y) - 6, 12, 12};
  const json body = {int(shirt.x) - half_w, int(head.y) - 4, 2 * half_w, int(feet.y - head.y) + 8};

  // Colour only: histogram backprojection and mean-shift.
  NodeHarness hist(reg, "color.histogram_model", {{"region", torso}});
  NodeHarness prob(reg, "color.backproject");
  NodeHarness colour(reg, "track.color_blob", {{"region", torso}});
  // Combined: every blob of the shirt colour is where a person may be; the contour tells them apart.
  NodeHarness ncc(reg, "color.ncc_model", {{"region", torso}, {"k", 2}});
  NodeHarness blobs(reg, "blob.extract", {{"min_size", 30}});
  NodeHarness mask(reg, "track.person_mask",
                   {{"dilate", 6}, {"head_height", 0.6}, {"head_width", 0.7}, {"legs_height", 1.2}});
  NodeHarness canny(reg, "edge.canny", {{"low", 50}, {"high", 150}});
  NodeHarness contour(reg, "track.hausdorff",
                      {{"region", body},
                       {"fraction", 0.7},
                       {"max_distance", 4},
                       {"delta", 2},
                       {"search", 12},
                       {"predict", true},
                       {"max_points", 400}});
  Crossing r;
  for (int i = 0; i < kFrames; ++i) {
    cam.clock().set(kDt * i);
    EXPECT_TRUE(cam.step()) << cam.error();
    const cv::Mat& frame = need(cam.out<cv::Mat>("image"), "camera image");
    hist.push("image", frame);
    EXPECT_TRUE(hist.step()) << hist.error();
    prob.push("image", frame);
    prob.push("model", need(hist.out<cv::Mat>("model"), "histogram model"));
    EXPECT_TRUE(prob.step()) << prob.error();
    colour.push("image", need(prob.out<cv::Mat>("image"), "backprojection"));
    EXPECT_TRUE(colour.step()) << colour.error();
    const Blobs& c = need(colour.out<Blobs>("blobs"), "colour blobs");
    r.colour_x.push_back(c.empty() ? -1 : c[0].centroid[0]);

    ncc.push("image", frame);
    EXPECT_TRUE(ncc.step()) << ncc.error();
    const Masks& m = need(ncc.out<Masks>("masks"), "NCC masks");
    blobs.push("masks", m);
    EXPECT_TRUE(blobs.step()) << blobs.error();
    mask.push("blobs", need(blobs.out<Blobs>("blobs"), "blobs"));
    mask.push("masks", m);
    EXPECT_TRUE(mask.step()) << mask.error();
    canny.push("image", frame);
    EXPECT_TRUE(canny.step()) << canny.error();
    contour.push("edges", need(canny.out<cv::Mat>("edges"), "edges"));
    contour.push("mask", need(mask.out<cv::Mat>("mask"), "person mask"));
    EXPECT_TRUE(contour.step()) << contour.error();
    const Blobs& k = need(contour.out<Blobs>("blobs"), "contour blobs");
    r.combined_x.push_back(k.empty() ? -1 : k[0].centroid[0]);
  }
  const double t = kDt * (kFrames - 1);
  const auto a = world->person_at(0, t), b = world->person_at(1, t);
  if (!a || !b) throw std::runtime_error("a person is not in the world at the end");
  r.a_end = pixel(scenario, a->pos.x(), a->pos.y(), 1).x;
  r.b_end = pixel(scenario, b->pos.x(), b->pos.y(), 1).x;
  sim::unregister_world("person-crossing");
  return r;
}

// The last reported position (frames without a report keep the one before, as eval-track does).
double last_of(const std::vector<double>& xs) {
  double last = -1;
  for (double x : xs)
    if (x >= 0) last = x;
  return last;
}

TEST(PersonCrossing, ColourAloneSwapsTheCombinedTrackerKeepsThePerson) {
  const Crossing r = run();
  for (size_t i = 0; i < r.colour_x.size(); ++i)
    std::printf("frame %2zu  colour x %6.1f  combined x %6.1f\n", i, r.colour_x[i], r.combined_x[i]);
  std::printf("end: A at x %.1f, B at x %.1f\n", r.a_end, r.b_end);
  ASSERT_GT(std::abs(r.a_end - r.b_end), 200);  // they have crossed and are well apart
  const double colour = last_of(r.colour_x), combined = last_of(r.combined_x);
  // Colour only ends on B (the identity swapped) ...
  EXPECT_LT(std::abs(colour - r.b_end), std::abs(colour - r.a_end)) << "colour-only tracker at x " << colour;
  // ... the combined tracker on A.
  EXPECT_LT(std::abs(combined - r.a_end), 30) << "combined tracker at x " << combined;
}

}  // namespace
}  // namespace fovea::testing
