// hw.ptu, hw.base and hw.laser with the sim back-end: through the node harness (configuration,
// caps, stalls, scans) and in the deterministic runtime (command deadlines and emergency stop).
#include <gtest/gtest.h>

#include <fstream>

#include "engine/runtime.hpp"
#include "hw/sim/world_registry.hpp"
#include "tests/hw/hw_test_support.hpp"
#include "tests/support/harness.hpp"
#include "tests/support/test_nodes.hpp"

namespace fovea::testing {
namespace {

namespace fs = std::filesystem;

// A world registered under a name for the test's lifetime.
class WorldFixture : public ::testing::Test {
 protected:
  void use(const std::string& scenario_json) {
    world_ = std::make_shared<sim::World>(scenario_from(scenario_json));
    sim::register_world(name_, world_);
  }
  void TearDown() override { sim::unregister_world(name_); }
  json with_world(json params) const {
    params["world"] = name_;
    return params;
  }
  std::string name_ = "device-nodes-test";
  std::shared_ptr<sim::World> world_;
};


// Steps a source node `n` waves of `dt` each.
void run(NodeHarness& h, int n, double dt) {
  for (int i = 0; i < n; ++i) {
    h.clock().advance(dt);
    ASSERT_TRUE(h.step()) << h.error();
  }
}

using PtuNodeTest = WorldFixture;

// The PTU behaviour tests for both back-ends are in ptu_node_test.cpp.

TEST_F(PtuNodeTest, LimitsOutsideTheDevicesRangeAreAConfigurationError) {
  use(dark_world());
  try {
    NodeHarness h(hw_registry(), "hw.ptu", with_world({{"tilt_limits", {-9, 0}}}));
    FAIL() << "configured";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("tilt_limits"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("beyond the device's range"), std::string::npos) << e.what();
  }
}

using BaseNodeTest = WorldFixture;

TEST_F(BaseNodeTest, SpeedAndAccelerationCapsHoldWhateverIsCommanded) {
  use(dark_world());
  fs::path journal = fs::temp_directory_path() / "fovea-base-caps.jsonl";
  fs::remove(journal);
  NodeHarness h(hw_registry(), "hw.base",
                with_world({{"max_v", 0.5}, {"max_acc", 0.4}, {"journal", journal.string()}}));
  h.push("cmd", Twist{3.0, 0});  // six times the cap
  double last_v = 0;
  for (int i = 0; i < 60; ++i) {
    run(h, 1, 0.05);
    double v = h.out<BasePose>("odom")->v;
    EXPECT_LE(v, 0.5 + 1e-9);
    EXPECT_LE(v - last_v, 0.4 * 0.05 + 1e-9) << "wave " << i;
    last_v = v;
  }
  EXPECT_NEAR(last_v, 0.5, 1e-9);
  EXPECT_GT(h.out<BasePose>("odom")->x, 0.8);
  // The journal holds what the device was told: never above the cap, ramped.
  std::ifstream in(journal);
  std::string line;
  double prev = 0;
  int lines = 0;
  while (std::getline(in, line)) {
    json j = json::parse(line);
    EXPECT_EQ(j["why"], "cmd");
    EXPECT_LE(j["v"].get<double>(), 0.5 + 1e-9);
    EXPECT_LE(j["v"].get<double>() - prev, 0.4 * 0.05 + 1e-6);
    prev = j["v"].get<double>();
    ++lines;
  }
  EXPECT_GE(lines, 20);  // one per ramp step until the cap
}

TEST_F(BaseNodeTest, CapsAboveTheRobotsLimitsAreRefused) {
  use(dark_world());
  EXPECT_THROW(NodeHarness(hw_registry(), "hw.base", with_world({{"max_v", 5.0}})), ConfigError);
}

TEST_F(BaseNodeTest, DrivingIntoAWallIsReportedAsStalledOnce) {
  use(dark_world("", R"(, "walls": [{"from": [1.0, -2], "to": [1.0, 2]}])"));
  NodeHarness h(hw_registry(), "hw.base", with_world({{"stall_time", 0.5}}));
  h.push("cmd", Twist{0.3, 0});
  run(h, 120, 0.05);  // 6 s: reaches the wall after ~2.5 s, then pushes against it
  EXPECT_EQ(count_events(h.all_events(), "base.stalled"), 1);
  auto world_events = world_->take_device_events();  // the world's own account
  EXPECT_TRUE(std::any_of(world_events.begin(), world_events.end(), [](const auto& e) { return e.name == "sim.collision"; }));
  EXPECT_LT(h.out<BasePose>("odom")->x, 1.0 - 0.2);      // the footprint stops it short of the wall
}

using LaserNodeTest = WorldFixture;

TEST_F(LaserNodeTest, AScanHasTheDescriptionsBeamsAndTheCapturePose) {
  use(dark_world("", R"(, "walls": [{"from": [2.0, -3], "to": [2.0, 3]}])"));
  NodeHarness h(hw_registry(), "hw.laser", with_world({}));
  EXPECT_DOUBLE_EQ(h.node().period(), 1.0 / world_->robot().laser.rate);
  h.push("base", BasePose{0.5, 0.25, 0.1});
  run(h, 1, 0.2);
  const Scan* s = h.out<Scan>("scan");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->ranges.size(), static_cast<size_t>(world_->robot().laser.beams));
  float ahead = s->ranges[s->ranges.size() / 2];
  EXPECT_GT(ahead, 1.0f);  // the wall 2 m ahead of the robot, less the laser's mount offset
  EXPECT_LT(ahead, 2.1f);
  const Pose& pose = h.output("scan").meta().pose;
  ASSERT_TRUE(pose.x && pose.heading);
  EXPECT_DOUBLE_EQ(*pose.x, 0.5);
  EXPECT_DOUBLE_EQ(*pose.heading, 0.1);
}

// ---- in the deterministic runtime: deadlines and the emergency stop

const Registry& device_registry() {
  static const Registry r = [] {
    Registry reg;
    register_builtin_operators(reg);
    register_hw_nodes(reg);
    register_test_nodes(reg);
    return reg;
  }();
  return r;
}

struct Recorded {
  std::vector<Event> events;
  std::vector<std::pair<double, BasePose>> odom;
  std::vector<std::pair<double, PtuState>> ptu;
};

// test.command → hw.base (v 0.4, w 0.2) and hw.ptu (pan 2.7: a move of 1.4 s at full speed); 10
// commands each at 20 Hz (0.5 s), then silence until `until`.
// `at_wave` runs on each completed wave (the emergency-stop test presses the button there).
Recorded run_commands(const std::string& world, double until, const std::function<void(Runtime&, double)>& at_wave = {}) {
  std::string text = R"({"fovea": 1, "nodes": {
      "script": {"type": "test.command", "params": {"period": 0.05, "values": [
          [0.4, 0.2], [0.4, 0.2], [0.4, 0.2], [0.4, 0.2], [0.4, 0.2], [0.4, 0.2], [0.4, 0.2], [0.4, 0.2], [0.4, 0.2], [0.4, 0.2]]}},
      "gaze": {"type": "test.command", "params": {"period": 0.05, "values": [
          [2.7, 0], [2.7, 0], [2.7, 0], [2.7, 0], [2.7, 0], [2.7, 0], [2.7, 0], [2.7, 0], [2.7, 0], [2.7, 0]]}},
      "base": {"type": "hw.base", "params": {"world": ")" + world + R"("}},
      "ptu": {"type": "hw.ptu", "params": {"world": ")" + world + R"("}}},
    "edges": [["script.twist", "base.cmd"], ["gaze.ptu", "ptu.cmd"]]})";
  LoadResult lr = load_graph_text(text, "deadline.json", fs::temp_directory_path());
  EXPECT_TRUE(lr.ok());
  Diagnostics d = validate_graph(lr.graph, device_registry());
  for (const auto& e : d) ADD_FAILURE() << format(e);
  RunOptions opt;
  opt.deterministic = true;
  Runtime rt(device_registry(), std::move(lr.graph), opt);
  Recorded rec;
  std::mutex mu;
  rt.bus().subscribe({}, {}, [&](const Event& e) {
    std::lock_guard lock(mu);
    rec.events.push_back(e);
  });
  auto w = sim::find_world(world);
  rt.on_wave([&](const WaveMeta& m) {
    if (m.stamp >= until) {
      rt.stop();
      return;
    }
    sim::RobotState r = w->robot_at(m.stamp);
    rec.odom.emplace_back(m.stamp, r.pose);
    rec.ptu.emplace_back(m.stamp, r.ptu);
    if (at_wave) at_wave(rt, m.stamp);
  });
  rt.run();
  return rec;
}

using DeadlineTest = WorldFixture;

TEST_F(DeadlineTest, AMissedCommandDeadlineStopsTheBaseAndHoldsThePtuWithEvents) {
  use(dark_world());
  Recorded rec = run_commands(name_, 3.0);
  std::vector<std::string> timed_out;
  for (const auto& e : rec.events)
    if (e.name == "command.timeout") {
      timed_out.push_back(e.node + ":" + e.payload["action"].get<std::string>());
      EXPECT_GE(e.stamp, 0.5 + 0.45) << "the last command came at 0.45 s, the deadline is 0.5 s";
    }
  std::sort(timed_out.begin(), timed_out.end());
  EXPECT_EQ(timed_out, (std::vector<std::string>{"base:stop", "ptu:hold"}));
  // Moving while commanded, standing still at the end.
  auto moving_at = [&](double t) {
    for (const auto& [s, p] : rec.odom)
      if (s >= t) return std::abs(p.v) > 0.05;
    return false;
  };
  EXPECT_TRUE(moving_at(0.5));
  EXPECT_FALSE(rec.odom.back().second.v != 0 || rec.odom.back().second.w != 0);
  EXPECT_FALSE(rec.ptu.back().second.moving);
  EXPECT_LT(rec.ptu.back().second.pan, 2.7 - 0.3) << "held where it was, short of the target";
}

TEST_F(DeadlineTest, EmergencyStopStopsBaseAndPtuAtOnce) {
  use(dark_world());
  double pressed = -1;
  Recorded rec = run_commands(name_, 2.0, [&](Runtime& rt, double t) {
    if (pressed < 0 && t >= 0.3) {
      rt.estop("test");
      pressed = t;
    }
  });
  ASSERT_GE(pressed, 0);
  ASSERT_EQ(count_events(rec.events, "engine.estop"), 1);
  for (const auto& e : rec.events)
    if (e.name == "engine.estop") {
      std::vector<std::string> nodes = e.payload["nodes"].get<std::vector<std::string>>();
      std::sort(nodes.begin(), nodes.end());
      EXPECT_EQ(nodes, (std::vector<std::string>{"base", "ptu"}));
    }
  EXPECT_EQ(count_events(rec.events, "command.timeout"), 0) << "estop is not a missed deadline";
  // From the press on the base only brakes (at its deceleration limit) and stands still in time.
  const double decel = world_->robot().base.max_acc;
  double v_at_press = -1, prev = 0;
  for (const auto& [t, p] : rec.odom) {
    if (t < pressed) continue;
    if (v_at_press < 0) v_at_press = prev = p.v;
    EXPECT_LE(p.v, prev + 1e-12) << "t = " << t;
    prev = p.v;
    if (t > pressed + v_at_press / decel + 0.1) {
      EXPECT_EQ(p.v, 0) << "t = " << t;
    }
  }
  EXPECT_GT(v_at_press, 0.1);
  EXPECT_EQ(rec.odom.back().second.v, 0);
  EXPECT_FALSE(rec.ptu.back().second.moving);
}

}  // namespace
}  // namespace fovea::testing
