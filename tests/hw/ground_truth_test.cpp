// hw/sim/ground_truth: which objects the camera sees, where, and occlusion by walls and objects.
#include "hw/sim/ground_truth.hpp"

#include "hw_test_support.hpp"

namespace fovea::testing {
namespace {

sim::RobotState looking(double pan, double tilt) {
  sim::RobotState r;
  r.ptu.pan = pan;
  r.ptu.tilt = tilt;
  return r;
}

constexpr const char* kBalls = R"(, "objects": [
    {"name": "red", "type": "ball", "color": "red", "pos": [3, 0], "diameter": 0.3},
    {"name": "blue", "type": "ball", "color": "blue", "pos": [0, 3], "diameter": 0.3}])";

TEST(GroundTruth, TheBallAheadIsInViewNearTheImageCentre) {
  sim::World world(scenario_from(dark_world("", kBalls)));
  auto seen = sim::objects_in_view(world, looking(0, -0.25), 0, 0);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].name, "red");
  EXPECT_EQ(seen[0].type, "ball");
  EXPECT_EQ(seen[0].color, "red");
  // Straight ahead: the left camera sits 6 cm left of the axis, so the ball is right of centre.
  EXPECT_GT(seen[0].pixel.x(), 320);
  EXPECT_LT(seen[0].pixel.x(), 345);
  EXPECT_GT(seen[0].visible, 20);
  EXPECT_NEAR(seen[0].distance, 3.0, 0.3);
}

TEST(GroundTruth, ABallCutByTheImageBorderIsInViewButNotWhole) {
  sim::World world(scenario_from(dark_world("", kBalls)));
  const auto ahead = sim::objects_in_view(world, looking(0, -0.25), 0, 0);
  ASSERT_EQ(ahead.size(), 1u);
  EXPECT_TRUE(ahead[0].whole);
  EXPECT_EQ(ahead[0].outside, 0);
  // Panning right moves the red ball towards the image's left border and out: while every sample
  // is inside the image it may still be whole (the corners of its box reach further than the
  // ball); once some samples fall outside it never is.
  bool cut_seen = false;
  for (double pan = 0; pan < 0.8; pan += 0.01) {
    const auto seen = sim::objects_in_view(world, looking(-pan, -0.25), 0, 0);
    if (seen.empty()) break;
    if (seen[0].outside > 0) {
      EXPECT_FALSE(seen[0].whole) << "pan " << pan << ": " << seen[0].outside << " samples outside";
      cut_seen = true;
    }
  }
  EXPECT_TRUE(cut_seen) << "no pan put the ball across the border";
}

TEST(GroundTruth, PanningLeftBringsTheOtherBallIntoView) {
  sim::World world(scenario_from(dark_world("", kBalls)));
  auto seen = sim::objects_in_view(world, looking(1.5708, -0.35), 0, 0);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].name, "blue");
}

TEST(GroundTruth, AWallInBetweenHidesTheBall) {
  sim::World world(scenario_from(dark_world("", std::string(kBalls).substr(0, std::string(kBalls).size()) +
                                                    R"(, "walls": [{"from": [2, -1], "to": [2, 1]}])")));
  EXPECT_TRUE(sim::objects_in_view(world, looking(0, -0.25), 0, 0).empty());
}

}  // namespace
}  // namespace fovea::testing
