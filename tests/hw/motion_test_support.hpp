#pragma once
// Shared by the motion-control tests: synthetic laser scans of discs around the robot, and a
// closed loop that drives the simulated world with a controller on the virtual clock.

#include <cmath>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "engine/registry.hpp"
#include "engine/types.hpp"
#include "hw/motion/motion_control_node.hpp"
#include "hw/sim/world.hpp"

namespace fovea::testing {

// A registry with motion.control (hw/register.cpp lists it for the engine).
inline const Registry& motion_registry() {
  static const Registry registry = [] {
    Registry r;
    r.add<hw::MotionControl>();
    return r;
  }();
  return registry;
}

struct Disc {
  double x, y, r;  // laser frame (m)
};

// A 181-beam sweep over ±90° from the laser (8 m range) that sees only the given discs.
inline Scan scan_of(const std::vector<Disc>& discs, int beams = 181) {
  Scan s;
  s.angle_min = -M_PI / 2;
  s.angle_increment = M_PI / (beams - 1);
  s.range_min = 0.05;
  s.range_max = 8;
  for (int i = 0; i < beams; ++i) {
    double a = s.angle_min + i * s.angle_increment, dx = std::cos(a), dy = std::sin(a);
    double best = INFINITY;
    for (const auto& d : discs) {
      double b = dx * d.x + dy * d.y, c = d.x * d.x + d.y * d.y - d.r * d.r, disc = b * b - c;
      if (disc < 0) continue;
      double t = b - std::sqrt(disc);
      if (t > 0) best = std::min(best, t);
    }
    s.ranges.push_back(best <= s.range_max ? static_cast<float>(best) : INFINITY);
  }
  return s;
}

// What a closed-loop run saw: the robot's true path, the world's collisions, the last command.
struct LoopResult {
  std::vector<BasePose> path;
  std::vector<sim::WorldEvent> collisions;
  double end_time = 0;
  double min_wall_gap = INFINITY;  // least laser range seen (m), for the log
};

// Every laser period from t = 0 until `until` returns true or `seconds` pass: scan the world at
// the robot's state, ask `control` for a twist (given the scan, the odometry and the time), and
// command the base with it.
inline LoopResult drive(sim::World& world, double seconds,
                        const std::function<Twist(const Scan&, const BasePose&, double)>& control,
                        const std::function<bool()>& until = [] { return false; }) {
  LoopResult out;
  double period = 1.0 / world.robot().laser.rate;
  int64_t seq = 0;
  for (double t = 0; t <= seconds + 1e-9; t = static_cast<double>(++seq) * period) {
    sim::RobotState r = world.robot_at(t);
    out.path.push_back(r.pose);
    Scan scan = world.laser_scan(r, seq);
    for (float x : scan.ranges) out.min_wall_gap = std::min(out.min_wall_gap, static_cast<double>(x));
    world.command_base(control(scan, r.odometry, t), t);
    for (auto& e : world.take_device_events()) out.collisions.push_back(e);
    out.end_time = t;
    if (until()) break;
  }
  return out;
}

}  // namespace fovea::testing
