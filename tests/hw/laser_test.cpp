// Laser ranges against the geometry of a known room: every beam of a sweep inside a 5 m × 4 m
// room matches the ray/wall-face distance to 1 mm, and a beam at a cylinder stops at its surface.
#include <cmath>

#include <gtest/gtest.h>

#include "hw/sim/sim_devices.hpp"
#include "hw/sim/world.hpp"
#include "tests/hw/hw_test_support.hpp"

namespace fovea::testing {
namespace {

const char* kRoom = R"(, "rooms": [{"name": "room", "min": [0, 0], "max": [5, 4]}],
                      "wall": {"thickness": 0.1, "height": 2.5})";

// Distance along (cos a, sin a) from o to the first inner wall face (faces at 0.05 / 4.95 / 3.95).
double expected_range(double ox, double oy, double a) {
  double best = INFINITY, dx = std::cos(a), dy = std::sin(a);
  for (double x : {0.05, 4.95})
    if (std::abs(dx) > 1e-12 && (x - ox) / dx > 0) best = std::min(best, (x - ox) / dx);
  for (double y : {0.05, 3.95})
    if (std::abs(dy) > 1e-12 && (y - oy) / dy > 0) best = std::min(best, (y - oy) / dy);
  return best;
}

TEST(SimLaser, RangesMatchKnownRoomToOneMillimetre) {
  sim::Scenario s = scenario_from(dark_world("", kRoom));
  s.start = {1.5, 1.2, 0.4};
  s.robot.laser.noise = 0;
  s.robot.laser.range_max = 20;
  auto world = std::make_shared<sim::World>(s);
  auto laser = sim::make_sim_laser(world);
  Scan scan = laser->scan(0);
  ASSERT_EQ(scan.ranges.size(), static_cast<size_t>(s.robot.laser.beams));
  const auto& mount = s.robot.laser.mount.xyz;
  double ox = 1.5 + std::cos(0.4) * mount.x() - std::sin(0.4) * mount.y();
  double oy = 1.2 + std::sin(0.4) * mount.x() + std::cos(0.4) * mount.y();
  double worst = 0;
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    double a = 0.4 + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    double want = expected_range(ox, oy, a);
    worst = std::max(worst, std::abs(scan.ranges[i] - want));
    EXPECT_NEAR(scan.ranges[i], want, 1e-3) << "beam " << i;
  }
  RecordProperty("worst_error_m", std::to_string(worst));
}

TEST(SimLaser, BeamStopsAtCylinderSurface) {
  sim::Scenario s = scenario_from(dark_world("", std::string(kRoom) + R"(, "objects": [
      {"name": "c", "type": "cylinder", "pos": [3.5, 1.2], "diameter": 0.4, "height": 1.0}])"));
  s.start = {1.0, 1.2, 0.0};
  s.robot.laser.noise = 0;
  sim::World world(s);
  Scan scan = world.laser_scan(world.robot_at(0), 0);
  size_t mid = scan.ranges.size() / 2;  // straight ahead
  double origin = 1.0 + s.robot.laser.mount.xyz.x();
  EXPECT_NEAR(scan.ranges[mid], 3.5 - 0.2 - origin, 1e-3);
}

TEST(SimLaser, NoiseIsSeededAndBeyondRangeIsInfinite) {
  sim::Scenario s = scenario_from(dark_world("", kRoom));
  s.start = {1.5, 1.2, 0.4};
  s.robot.laser.noise = 0.01;
  s.robot.laser.range_max = 2.0;
  sim::World world(s);
  Scan a = world.laser_scan(world.robot_at(0), 3), b = world.laser_scan(world.robot_at(0), 3),
       c = world.laser_scan(world.robot_at(0), 4);
  EXPECT_EQ(a.ranges, b.ranges);
  EXPECT_NE(a.ranges, c.ranges);
  int inf = 0;
  for (float r : a.ranges) inf += std::isinf(r) ? 1 : 0;
  EXPECT_GT(inf, 0);  // the far wall is beyond 2 m in some directions
}

}  // namespace
}  // namespace fovea::testing
