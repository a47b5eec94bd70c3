// Base odometry integrates commanded motion under the speed and acceleration limits; the PTU keeps
// its position, speed and acceleration limits and reaches its targets on time.
#include <cmath>

#include <gtest/gtest.h>

#include "hw/sim/diff_drive.hpp"
#include "hw/sim/ptu_dynamics.hpp"
#include "hw/sim/sim_devices.hpp"
#include "hw/sim/world.hpp"
#include "tests/hw/hw_test_support.hpp"

namespace fovea::testing {
namespace {

TEST(SimBase, StraightLineWithAccelerationRamp) {
  fovea::BaseLimits lim{1.0, 2.0, 0.5, 1.0};
  sim::DiffDriveBase base(lim, {1.0, 2.0, 0.0}, 0, 1);
  base.command({0.5, 0}, 0);
  base.advance_to(5.0);
  // 1 s ramp to 0.5 m/s, then 4 s at speed: 0.25 + 2.0 m.
  EXPECT_NEAR(base.odometry().x, 1.0 + 2.25, 1e-3);
  EXPECT_NEAR(base.odometry().y, 2.0, 1e-9);
  EXPECT_NEAR(base.odometry().v, 0.5, 1e-12);
}

TEST(SimBase, ArcMatchesClosedForm) {
  fovea::BaseLimits lim{1.0, 2.0, 1000, 1000};
  sim::DiffDriveBase base(lim, {0, 0, 0}, 0, 1);
  base.command({0.4, 0.5}, 0);
  base.advance_to(3.0);
  double v = 0.4, w = 0.5, T = 3.0;
  EXPECT_NEAR(base.odometry().heading, w * T, 1e-3);
  EXPECT_NEAR(base.odometry().x, v / w * std::sin(w * T), 1e-3);
  EXPECT_NEAR(base.odometry().y, v / w * (1 - std::cos(w * T)), 1e-3);
}

TEST(SimBase, SpeedAndAccelerationCapsHold) {
  fovea::BaseLimits lim{0.8, 1.5, 0.8, 2.0};
  sim::DiffDriveBase base(lim, {0, 0, 0}, 0, 1);
  base.command({5.0, -9.0}, 0);  // far beyond the caps
  double v_prev = 0, w_prev = 0;
  for (int k = 1; k <= 3000; ++k) {
    base.advance_to(k * 1e-3);
    const BasePose& p = base.odometry();
    ASSERT_LE(std::abs(p.v), 0.8 + 1e-12);
    ASSERT_LE(std::abs(p.w), 1.5 + 1e-12);
    ASSERT_LE(std::abs(p.v - v_prev), 0.8 * 1e-3 + 1e-12);
    ASSERT_LE(std::abs(p.w - w_prev), 2.0 * 1e-3 + 1e-12);
    v_prev = p.v, w_prev = p.w;
  }
  EXPECT_DOUBLE_EQ(base.odometry().v, 0.8);
  EXPECT_DOUBLE_EQ(base.odometry().w, -1.5);
}

TEST(SimBase, ScenarioDriveScriptAndSimDevice) {
  sim::Scenario s = scenario_from(dark_world(R"(, "drive": [{"at": 0, "v": 0.4, "w": 0}, {"at": 4, "v": 0, "w": 0}])"));
  auto world = std::make_shared<sim::World>(s);
  // B21: 0.8 m/s² → 0.5 s ramp up and 0.5 s down: 0.4·4 = 1.6 m.
  EXPECT_NEAR(world->robot_at(6).pose.x, 1.6, 2e-3);
  auto base = sim::make_sim_base(world);
  base->command({0, 0.5}, 6);  // takes over from the script
  BasePose odo = base->odometry(8);
  EXPECT_NEAR(odo.heading, 0.5 * 2 - 0.5 * 0.25 / 2, 2e-3);  // 0.25 s ramp at 2 rad/s²
  EXPECT_NEAR(odo.x, 1.6, 2e-3);
}

fovea::PtuAxisLimits axis(double lo, double hi, double v, double a) { return {lo, hi, v, a}; }

TEST(SimPtu, TrapezoidalMoveKeepsLimitsAndArrivesOnTime) {
  sim::PtuDynamics ptu(axis(-1, 1, 1.0, 2.0), axis(-0.5, 0.5, 1.0, 2.0), 0, 0);
  ptu.command({PtuCmd::Mode::absolute, 0.8, -0.3}, 0);
  double prev = 0, arrived = -1;
  for (int k = 1; k <= 2500; ++k) {
    ptu.advance_to(k * 1e-3);
    PtuState st = ptu.state();
    ASSERT_LE(std::abs(st.pan_speed), 1.0 + 1e-12) << "t=" << k * 1e-3;
    ASSERT_LE(std::abs(st.pan_speed - prev) / 1e-3, 2.0 + 1e-6) << "t=" << k * 1e-3;
    ASSERT_LE(std::abs(st.tilt_speed), 1.0 + 1e-12);
    prev = st.pan_speed;
    if (arrived < 0 && std::abs(st.pan - 0.8) < 1e-9 && st.pan_speed == 0) arrived = k * 1e-3;
  }
  // 0.25 rad to accelerate, 0.3 rad at 1 rad/s, 0.25 rad to brake: 0.5 + 0.3 + 0.5 s.
  EXPECT_NEAR(arrived, 1.3, 0.01);
  EXPECT_NEAR(ptu.state().tilt, -0.3, 1e-9);
  EXPECT_FALSE(ptu.state().moving);
}

TEST(SimPtu, TargetBeyondLimitIsClampedAndReported) {
  sim::PtuDynamics ptu(axis(-1, 1, 1.0, 2.0), axis(-0.5, 0.5, 1.0, 2.0), 0, 0);
  ptu.command({PtuCmd::Mode::absolute, 2.5, -3.0}, 0);
  EXPECT_TRUE(ptu.state().at_limit);
  for (int k = 1; k <= 3000; ++k) {
    ptu.advance_to(k * 1e-3);
    ASSERT_LE(ptu.state().pan, 1.0);
    ASSERT_GE(ptu.state().tilt, -0.5);
  }
  EXPECT_DOUBLE_EQ(ptu.state().pan, 1.0);
  EXPECT_DOUBLE_EQ(ptu.state().tilt, -0.5);
}

TEST(SimPtu, VelocityModeBrakesBeforeTheLimit) {
  sim::PtuDynamics ptu(axis(-1, 1, 1.0, 2.0), axis(-0.5, 0.5, 1.0, 2.0), 0, 0);
  ptu.command({PtuCmd::Mode::velocity, 0.9, 0}, 0);
  double prev = 0, max_speed = 0;
  for (int k = 1; k <= 3000; ++k) {
    ptu.advance_to(k * 1e-3);
    PtuState st = ptu.state();
    ASSERT_LE(st.pan, 1.0);
    ASSERT_LE(std::abs(st.pan_speed - prev) / 1e-3, 2.0 + 1e-6);
    max_speed = std::max(max_speed, st.pan_speed);
    prev = st.pan_speed;
  }
  EXPECT_NEAR(max_speed, 0.9, 1e-9);
  EXPECT_NEAR(ptu.state().pan, 1.0, 1e-3);
  EXPECT_NEAR(ptu.state().pan_speed, 0.0, 1e-9);
  ptu.command({PtuCmd::Mode::relative, -0.5, 0}, 3.0);  // relative to the last target (the limit)
  ptu.advance_to(5.0);
  EXPECT_NEAR(ptu.state().pan, 0.5, 1e-6);
}

}  // namespace
}  // namespace fovea::testing
