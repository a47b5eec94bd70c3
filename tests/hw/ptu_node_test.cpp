// hw.ptu through the node harness, the same behaviour tests for both back-ends: `sim` (the
// simulated robot's PTU on the virtual clock) and `serial` (the PTU-D46 protocol against a
// simulated unit on a pseudo-terminal, tests/hw/ptu_pty_device.hpp, moving in real time).
#include <gtest/gtest.h>

#include "hw/sim/world_registry.hpp"
#include "tests/hw/hw_test_support.hpp"
#include "tests/hw/ptu_pty_device.hpp"
#include "tests/support/harness.hpp"

namespace fovea::testing {
namespace {


class PtuNodeTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (serial()) {
      dev_ = std::make_unique<PtyPtu>(PtyPtuOptions{.verbose = false});
    } else {
      world_ = std::make_shared<sim::World>(scenario_from(dark_world()));
      sim::register_world(kWorld, world_);
    }
  }
  void TearDown() override {
    h_.reset();
    if (!serial()) sim::unregister_world(kWorld);
  }
  bool serial() const { return GetParam() == "serial"; }

  NodeHarness& make(json params = json::object()) {
    params["backend"] = GetParam();
    if (serial()) {
      params["device"] = dev_->path();
      params["baud"] = 115200;
      params["robot"] = (source_dir() / "graphs" / "robots" / "b21.json").string();
    } else {
      params["world"] = kWorld;
    }
    h_ = std::make_unique<NodeHarness>(hw_registry(), "hw.ptu", params);
    return *h_;
  }

  // One wave 50 ms later. On the serial line the state comes from the back-end's position polls,
  // so the wave waits until the unit has answered two more queries (a fresh PP and TP): the
  // test is paced by the device, not by a sleep.
  void wave() {
    if (serial()) {
      size_t n = dev_->command_count();
      ASSERT_TRUE(dev_->wait_until([&] { return dev_->command_count() >= n + 2; })) << "the back-end stopped polling";
    }
    h_->clock().advance(0.05);
    ASSERT_TRUE(h_->step()) << h_->error();
  }
  // Waves until `name` has been emitted (or `max` waves); true when it was.
  bool waves_until_event(const std::string& name, int max = 200) {
    for (int i = 0; i < max; ++i) {
      wave();
      if (::testing::Test::HasFatalFailure()) return false;
      if (count_events(h_->events(), name) > 0) return true;
    }
    return false;
  }
  const PtuState& state() const { return *h_->out<PtuState>("state"); }

  static constexpr const char* kWorld = "ptu-node-test";
  std::unique_ptr<PtyPtu> dev_;
  std::shared_ptr<sim::World> world_;
  std::unique_ptr<NodeHarness> h_;
};

constexpr double kTol = 0.005;  // rad; the unit's step is 0.0009 rad

TEST_P(PtuNodeTest, AnAbsoluteCommandIsReachedOnceAndTheStateShowsIt) {
  NodeHarness& h = make();
  h.push("cmd", PtuCmd{PtuCmd::Mode::absolute, 0.3, -0.2});
  ASSERT_TRUE(waves_until_event("ptu.reached"));
  EXPECT_NEAR(state().pan, 0.3, kTol);
  EXPECT_NEAR(state().tilt, -0.2, kTol);
  EXPECT_FALSE(state().moving);
  for (int i = 0; i < 5; ++i) wave();
  // The latest input re-reads the same command every wave: it is applied, and reached, once.
  EXPECT_EQ(count_events(h.all_events(), "ptu.reached"), 1);
  EXPECT_EQ(count_events(h.all_events(), "ptu.limit"), 0);
  if (serial()) {
    EXPECT_NEAR(static_cast<double>(dev_->pan_steps()) * 185.1428 / 3600 * M_PI / 180, 0.3, kTol);
  }
}

TEST_P(PtuNodeTest, ACommandBeyondTheLimitsIsClampedAndReported) {
  NodeHarness& h = make({{"pan_limits", {-0.5, 0.5}}});
  h.push("cmd", PtuCmd{PtuCmd::Mode::absolute, 2.0, 0});
  wave();
  ASSERT_EQ(count_events(h.events(), "ptu.limit"), 1);
  const Event& e = *std::find_if(h.events().begin(), h.events().end(), [](const Event& x) { return x.name == "ptu.limit"; });
  EXPECT_EQ(e.payload["axis"], "pan");
  EXPECT_DOUBLE_EQ(e.payload["requested"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(e.payload["limit"].get<double>(), 0.5);
  ASSERT_TRUE(waves_until_event("ptu.reached"));
  EXPECT_NEAR(state().pan, 0.5, kTol);
}

TEST_P(PtuNodeTest, RelativeCommandsAddUpFromTheLastTarget) {
  NodeHarness& h = make();
  h.push("cmd", PtuCmd{PtuCmd::Mode::relative, 0.1, 0});
  wave();
  h.push("cmd", PtuCmd{PtuCmd::Mode::relative, 0.1, -0.05});  // before the first has finished
  ASSERT_TRUE(waves_until_event("ptu.reached"));
  EXPECT_NEAR(state().pan, 0.2, kTol);
  EXPECT_NEAR(state().tilt, -0.05, kTol);
}

TEST_P(PtuNodeTest, HoldStopsAMoveWhereItIs) {
  NodeHarness& h = make({{"rate", 50}});
  h.push("cmd", PtuCmd{PtuCmd::Mode::absolute, 2.5, 0});  // ~1.3 s at the B21's 2 rad/s
  for (int i = 0; i < 100 && !(h.out<PtuState>("state") && state().pan > 0.1); ++i) wave();
  ASSERT_GT(state().pan, 0.1) << "the move never started";
  h.node().safe_action("cmd");  // what the runtime does when the command deadline passes
  if (serial()) {
    ASSERT_TRUE(dev_->wait_until([&] { return !dev_->moving(); }, std::chrono::seconds(3)))
        << "pan " << dev_->pan_steps() << " target " << dev_->pan_target();
  }
  for (int i = 0; i < 30; ++i) wave();
  EXPECT_FALSE(state().moving);
  EXPECT_LT(state().pan, 1.2) << "held near where it was, far short of the target";
  EXPECT_EQ(count_events(h.all_events(), "ptu.reached"), 0);
  if (serial()) {
    EXPECT_FALSE(dev_->moving());
    if (dev_->moving()) {
      std::string all;
      for (const auto& c : dev_->commands()) all += c + "|";
      ADD_FAILURE() << all << " pan " << dev_->pan_steps() << " target " << dev_->pan_target();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, PtuNodeTest, ::testing::Values("sim", "serial"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(PtuNodeSerial, ASerialBackEndWithoutADeviceOrRobotIsAClearError) {
  try {
    NodeHarness h(hw_registry(), "hw.ptu", {{"backend", "serial"}});
    FAIL() << "configured";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("needs `device`"), std::string::npos) << e.what();
  }
  try {
    NodeHarness h(hw_registry(), "hw.ptu", {{"backend", "serial"}, {"device", "/dev/null-ptu"},
                                            {"robot", (source_dir() / "graphs" / "robots" / "b21.json").string()}});
    FAIL() << "configured";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/null-ptu"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fovea::testing
