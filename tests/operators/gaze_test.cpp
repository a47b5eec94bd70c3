// geometry.gaze: the paper's increment α = (x_B/2 − x)/x_B · γ from the B21's field of view, its
// signs (person left of centre → pan > 0 = left, above → tilt > 0 = up, REP 103), dead band, gain,
// pan-only, blob choice and the missing robot description.

#include <cmath>

#include "person_test_support.hpp"

namespace fovea::testing {
namespace {

const double kFovX = 2 * std::atan(640.0 / (2 * 540.0));  // B21: 640x480, f = 540 px
const double kFovY = 2 * std::atan(480.0 / (2 * 540.0));

NodeHarness gaze(json params = json::object()) {
  params["robot"] = b21();
  return NodeHarness(builtin_registry(), "geometry.gaze", std::move(params));
}

const PtuCmd* step(NodeHarness& h, Blobs blobs) {
  h.push("blobs", std::move(blobs));
  EXPECT_TRUE(h.step()) << h.error();
  return h.out<PtuCmd>("cmd");
}

TEST(Gaze, PersonLeftOfCentrePansLeftAndAboveTiltsUp) {
  NodeHarness h = gaze();
  const PtuCmd* c = step(h, {blob_at(160, 120)});
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->mode, PtuCmd::Mode::relative);
  EXPECT_GT(c->pan, 0);
  EXPECT_GT(c->tilt, 0);
  EXPECT_NEAR(c->pan, (320.0 - 160) / 640 * kFovX, 1e-12);
  EXPECT_NEAR(c->tilt, (240.0 - 120) / 480 * kFovY, 1e-12);
  c = step(h, {blob_at(600, 400)});  // right and below: pan right, tilt down
  EXPECT_NEAR(c->pan, (320.0 - 600) / 640 * kFovX, 1e-12);
  EXPECT_NEAR(c->tilt, (240.0 - 400) / 480 * kFovY, 1e-12);
  EXPECT_LT(c->pan, 0);
  EXPECT_LT(c->tilt, 0);
}

TEST(Gaze, DeadBandGainAndPanOnly) {
  NodeHarness h = gaze({{"deadband", 0.01}});
  const PtuCmd* c = step(h, {blob_at(323, 200)});  // 3 px right: 0.005 rad, inside the band
  EXPECT_EQ(c->pan, 0.0);
  EXPECT_GT(c->tilt, 0.01);
  h.set_param("gain", 0.5);
  h.set_param("tilt", false);
  c = step(h, {blob_at(0, 0)});
  EXPECT_NEAR(c->pan, 0.5 * kFovX / 2, 1e-12);  // the left border: half the field of view, halved
  EXPECT_EQ(c->tilt, 0.0);
}

TEST(Gaze, FollowsTheLargestBlobOfItsColourAndNothingWithout) {
  NodeHarness h = gaze();
  Blob big = blob_at(100, 240, "red");
  big.size = 5000;
  Blob small = blob_at(500, 240);
  const PtuCmd* c = step(h, {big, small});
  EXPECT_LT(c->pan, 0);  // the person at 500, not the larger red blob at 100
  EXPECT_EQ(step(h, {big}), nullptr);
  EXPECT_EQ(step(h, {}), nullptr);
}

// While the PTU moves, every frame in flight asks for the same increment again: relative commands
// add up and overshoot, targets from the capture reference name the same place.
TEST(Gaze, CaptureReferenceCommandsTheSameTargetFromFramesInFlight) {
  NodeHarness h = gaze({{"reference", "capture"}});
  const PtuCmd* c = step(h, {blob_at(160, 240)});  // no pose, no PTU state yet: relative
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->mode, PtuCmd::Mode::relative);
  const double alpha = (320.0 - 160) / 640 * kFovX;
  PtuState at;
  at.pan = 0.2;
  at.tilt = -0.1;
  h.push("ptu", at);
  for (int frame = 0; frame < 3; ++frame) {  // the PTU has not moved yet: the same target each time
    c = step(h, {blob_at(160, 240)});
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->mode, PtuCmd::Mode::absolute);
    EXPECT_NEAR(c->pan, 0.2 + alpha, 1e-12);
    EXPECT_NEAR(c->tilt, -0.1, 1e-12);  // the person is at mid-height: inside the dead band
  }
  h.set_param("tilt", false);
  c = step(h, {blob_at(160, 0)});
  EXPECT_NEAR(c->tilt, -0.1, 1e-12);  // pan only: the tilt stays where it was
  h.set_param("reference", "ptu");
  c = step(h, {blob_at(160, 240)});
  EXPECT_EQ(c->mode, PtuCmd::Mode::relative);
  EXPECT_NEAR(c->pan, alpha, 1e-12);
}

TEST(Gaze, NeedsARobotDescription) {
  try {
    NodeHarness h(builtin_registry(), "geometry.gaze");
    FAIL() << "configured without a robot description";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("robot"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fovea::testing
