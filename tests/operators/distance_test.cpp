// geometry.stereo_distance and geometry.mono_distance: z on exact disparities of points projected
// through the B21's lenses, direction and distance in the base frame through the mounting chain
// (REP 103: a person to the left has heading > 0), the PTU's pan, rejected pairs, and the shirt
// height law z = f·H/h.

#include <cmath>

#include "person_test_support.hpp"

namespace fovea::testing {
namespace {

constexpr double kBaseline = 0.12;
// The stereo pair's centre in the base frame at pan = tilt = 0 (b21.json: PTU mount + camera mount).
constexpr double kPairX = 0.1 + 0.04, kPairZ = 1.2 + 0.08;

NodeHarness node(const std::string& type, json params = json::object()) {
  params["robot"] = b21();
  return NodeHarness(builtin_registry(), type, std::move(params));
}

// Blobs of a point (x, y, z) of the left camera's optical frame in both images.
void push_stereo(NodeHarness& h, double x, double y, double z) {
  const cv::Point2d l = b21_pixel(x, y, z, 0), r = b21_pixel(x - kBaseline, y, z, 1);
  h.push("left", Blobs{blob_at(l.x, l.y)});
  h.push("right", Blobs{blob_at(r.x, r.y)});
}

TEST(StereoDistance, DepthFromExactDisparities) {
  NodeHarness h = node("geometry.stereo_distance");
  for (double z : {1.0, 1.5, 2.0, 3.0, 4.0, 6.0}) {
    // Straight ahead of the pair's centre (left camera's optical x = +b/2), on the optical axis' height.
    push_stereo(h, kBaseline / 2, 0, z);
    ASSERT_TRUE(h.step()) << h.error();
    const JsonValue* d = h.out<JsonValue>("distance");
    ASSERT_NE(d, nullptr) << z;
    EXPECT_NEAR(d->value["z"].get<double>(), z, 1e-6 * z);
    EXPECT_NEAR(d->value["disparity"].get<double>(), kBaseline * 540 / z, 1e-6);
    const Goal* g = h.out<Goal>("goal");
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(g->kind, Goal::Kind::relative);
    EXPECT_NEAR(g->distance, kPairX + z, 1e-6);
    EXPECT_NEAR(g->heading, 0, 1e-9);
    EXPECT_NEAR(d->value["point"][2].get<double>(), kPairZ, 1e-6);
    EXPECT_FALSE(g->keep_distance.has_value());
  }
}

TEST(StereoDistance, OffAxisPersonLeftHasPositiveHeading) {
  NodeHarness h = node("geometry.stereo_distance", {{"keep_distance", 1.2}});
  // 0.8 m to the left of the pair's centre (optical x points right), 0.3 m lower, 2.5 m ahead:
  // far off the axis, where the lens moves points most.
  push_stereo(h, kBaseline / 2 - 0.8, 0.3, 2.5);
  ASSERT_TRUE(h.step()) << h.error();
  const Goal* g = h.out<Goal>("goal");
  ASSERT_NE(g, nullptr);
  EXPECT_NEAR(g->heading, std::atan2(0.8, kPairX + 2.5), 1e-6);
  EXPECT_NEAR(g->distance, std::hypot(0.8, kPairX + 2.5), 1e-6);
  EXPECT_EQ(g->keep_distance, 1.2);
}

TEST(StereoDistance, PanOfThePtuTurnsTheDirection) {
  NodeHarness h = node("geometry.stereo_distance");
  PtuState ptu;
  ptu.pan = 0.4;  // the PTU looks 0.4 rad to the left
  h.push("ptu", ptu);
  push_stereo(h, kBaseline / 2, 0, 3.0);
  ASSERT_TRUE(h.step()) << h.error();
  const Goal* g = h.out<Goal>("goal");
  ASSERT_NE(g, nullptr);
  // The pan axis sits 0.1 m ahead of the base origin; the person 3.04 m from it along the pan.
  const double x = 0.1 + 3.04 * std::cos(0.4), y = 3.04 * std::sin(0.4);
  EXPECT_NEAR(g->heading, std::atan2(y, x), 1e-6);
  EXPECT_NEAR(g->distance, std::hypot(x, y), 1e-6);
}

TEST(StereoDistance, RejectsInconsistentPairs) {
  NodeHarness h = node("geometry.stereo_distance", {{"max_dy", 5}});
  h.push("left", Blobs{blob_at(300, 200)});
  h.push("right", Blobs{blob_at(310, 200)});  // negative disparity: behind the camera
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_EQ(h.out<Goal>("goal"), nullptr);
  h.push("left", Blobs{blob_at(330, 200)});
  h.push("right", Blobs{blob_at(300, 220)});  // 20 rows apart: not the same person
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_EQ(h.out<Goal>("goal"), nullptr);
  h.push("left", Blobs{blob_at(330, 200)});
  h.push("right", Blobs{});
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_EQ(h.out<JsonValue>("distance"), nullptr);
}

// A shirt of height H (m) at depth z straight ahead of the left camera, as a blob whose box
// spans its projected top and bottom rows.
Blob shirt_blob(double height, double z) {
  const cv::Point2d top = b21_pixel(0, -height / 2, z), bottom = b21_pixel(0, height / 2, z);
  Blob b;
  const int y0 = static_cast<int>(std::lround(top.y + 0.5)), y1 = static_cast<int>(std::lround(bottom.y + 0.5));
  b.bbox = {310, y0, 20, y1 - y0};
  b.centroid = {319.5, 239.5};
  b.size = 20.0 * (y1 - y0);
  b.color = "person";
  return b;
}

TEST(MonoDistance, DepthFromTheShirtHeight) {
  NodeHarness h = node("geometry.mono_distance");
  for (double z : {1.0, 2.0, 3.0, 4.0}) {
    const Blob shirt = shirt_blob(0.35, z);
    h.push("blobs", Blobs{shirt});
    ASSERT_TRUE(h.step()) << h.error();
    const JsonValue* d = h.out<JsonValue>("distance");
    ASSERT_NE(d, nullptr);
    // The box's edges are whole pixels: its height is off by up to one pixel (2 % at 4 m, 47 px).
    EXPECT_NEAR(d->value["z"].get<double>(), z, z / shirt.bbox[3]) << z;
    EXPECT_NEAR(h.out<Goal>("goal")->heading, std::atan2(kBaseline / 2, kPairX + z), 2e-3);
  }
  // The assumption is the law: a 0.6 m shirt read as 0.35 m is seen at 0.35/0.6 of its distance.
  h.push("blobs", Blobs{shirt_blob(0.6, 3.0)});
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_NEAR(h.out<JsonValue>("distance")->value["z"].get<double>(), 3.0 * 0.35 / 0.6, 0.02);
  h.set_param("shirt_height", 0.6);
  h.push("blobs", Blobs{shirt_blob(0.6, 3.0)});
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_NEAR(h.out<JsonValue>("distance")->value["z"].get<double>(), 3.0, 0.03);
}

// The paper's stop on person lost: after more than stop_after empty frames, one goal of distance 0
// (motion.control is then within its keep distance and stands); the next fix is a goal again.
TEST(MonoDistance, StopGoalAfterMoreThanStopAfterFramesWithoutThePerson) {
  NodeHarness h = node("geometry.mono_distance", {{"stop_after", 2}, {"keep_distance", 1.5}});
  h.push("blobs", Blobs{shirt_blob(0.35, 2.0)});
  ASSERT_TRUE(h.step()) << h.error();
  ASSERT_NE(h.out<Goal>("goal"), nullptr);
  int stops = 0;
  for (int frame = 0; frame < 6; ++frame) {
    h.push("blobs", Blobs{});
    ASSERT_TRUE(h.step()) << h.error();
    const Goal* g = h.out<Goal>("goal");
    if (frame < 2) {
      EXPECT_EQ(g, nullptr) << frame;  // two misses: the last goal stands
    }
    if (!g) continue;
    ++stops;
    EXPECT_EQ(frame, 2);  // the third miss
    EXPECT_EQ(g->distance, 0.0);
    EXPECT_EQ(g->heading, 0.0);
    EXPECT_EQ(g->keep_distance, 1.5);
  }
  EXPECT_EQ(stops, 1);  // once: motion.control's goal input keeps it
  h.push("blobs", Blobs{shirt_blob(0.35, 2.0)});
  ASSERT_TRUE(h.step()) << h.error();
  ASSERT_NE(h.out<Goal>("goal"), nullptr);
  EXPECT_GT(h.out<Goal>("goal")->distance, 1.5);
  h.set_param("stop_after", 0);  // never: the last goal stands however long the person is missed
  for (int frame = 0; frame < 4; ++frame) {
    h.push("blobs", Blobs{});
    ASSERT_TRUE(h.step()) << h.error();
    EXPECT_EQ(h.out<Goal>("goal"), nullptr);
  }
}

}  // namespace
}  // namespace fovea::testing
