// sim.camera through the node harness: frame size and type, stereo frames in one wave, the capture
// pose stamped from the latest inputs (or the simulator's truth when asked), end of stream at the
// world's duration, and a clear configuration error without a world.
#include <gtest/gtest.h>

#include "hw/sim/world_registry.hpp"
#include "tests/hw/hw_test_support.hpp"
#include "tests/support/harness.hpp"

namespace fovea::testing {
namespace {

class SimCameraTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto r = sim::load_scenario(source_dir() / "graphs" / "scenarios" / "office.json");
    for (const auto& e : r.errors) ADD_FAILURE() << format(e);
    world_ = std::make_shared<sim::World>(r.scenario);
    world_->set_duration(1.0);
    sim::register_world("camera-test", world_);
  }
  void TearDown() override { sim::unregister_world("camera-test"); }
  std::shared_ptr<sim::World> world_;
};

TEST_F(SimCameraTest, StereoFramesAndPoseFromInputs) {
  NodeHarness h(hw_registry(), "sim.camera", {{"world", "camera-test"}, {"mode", "stereo"}});
  PtuState ptu;
  ptu.pan = 0.25;
  ptu.tilt = -0.1;
  h.push("ptu", ptu);
  ASSERT_TRUE(h.step()) << h.error();
  const cv::Mat* left = h.out<cv::Mat>("image");
  const cv::Mat* right = h.out<cv::Mat>("right");
  ASSERT_TRUE(left && right);
  EXPECT_EQ(left->size(), cv::Size(640, 480));
  EXPECT_EQ(left->type(), CV_8UC3);
  EXPECT_GT(cv::norm(*left, *right, cv::NORM_L1), 0);  // two viewpoints
  const Pose& pose = h.output("image").meta().pose;
  ASSERT_TRUE(pose.pan && pose.tilt);
  EXPECT_DOUBLE_EQ(*pose.pan, 0.25);
  EXPECT_DOUBLE_EQ(*pose.tilt, -0.1);
  EXPECT_FALSE(pose.x.has_value());          // no base input, no truth_pose
  EXPECT_DOUBLE_EQ(h.node().period(), 0.1);  // the scenario's 10 Hz
}

TEST_F(SimCameraTest, TruthPoseAndEndOfStream) {
  NodeHarness h(hw_registry(), "sim.camera", {{"world", "camera-test"}, {"truth_pose", true}, {"rate", 20}});
  ASSERT_TRUE(h.step()) << h.error();
  const Pose& pose = h.output("image").meta().pose;
  ASSERT_TRUE(pose.x && pose.pan);
  EXPECT_DOUBLE_EQ(*pose.x, world_->scenario().start.x);
  EXPECT_NEAR(*pose.tilt, world_->scenario().start_tilt, 1e-9);
  EXPECT_FALSE(h.output("right"));
  h.clock().set(1.0);  // the world's duration
  ASSERT_TRUE(h.step());
  EXPECT_TRUE(h.eos());
  EXPECT_FALSE(h.output("image"));
}

TEST_F(SimCameraTest, NoWorldIsAConfigurationError) {
  try {
    NodeHarness h(hw_registry(), "sim.camera", {{"world", "no-such-world"}});
    FAIL() << "configure accepted a missing world";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no simulated world named \"no-such-world\""), std::string::npos) << e.what();
  }
}

TEST_F(SimCameraTest, LoadsScenarioParameterWhenNoWorldIsRegistered) {
  NodeHarness h(
      hw_registry(), "sim.camera",
      {{"world", "camera-test-own"}, {"scenario", (source_dir() / "graphs/scenarios/corridor.json").string()}});
  ASSERT_TRUE(h.step()) << h.error();
  ASSERT_TRUE(sim::find_world("camera-test-own"));
  EXPECT_EQ(sim::find_world("camera-test-own")->scenario().name, "corridor");
  sim::unregister_world("camera-test-own");
}

}  // namespace
}  // namespace fovea::testing
