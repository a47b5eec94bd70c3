#include "hw/sim/diff_drive.hpp"

#include <cmath>

namespace fovea::sim {

DiffDriveBase::DiffDriveBase(const fovea::BaseLimits& limits, const BasePose& start, double odometry_noise, uint64_t seed)
    : limits_(limits), pose_(start), odom_(start), odometry_noise_(odometry_noise), rng_(seed) {
  pose_.v = pose_.w = odom_.v = odom_.w = 0;
}

void DiffDriveBase::command(const Twist& cmd, double t) {
  advance_to(t);
  cmd_ = cmd;
  collided_ = false;
}

void DiffDriveBase::advance_to(double t) {
  advance_to(t, [](const BasePose&) { return false; });
}

// Exact integration along the arc of constant (v, w) over one step.
void DiffDriveBase::step(BasePose& p, double v, double w) const {
  double th = p.heading, dth = w * kStep;
  if (std::abs(w) > 1e-9) {
    p.x += v / w * (std::sin(th + dth) - std::sin(th));
    p.y -= v / w * (std::cos(th + dth) - std::cos(th));
  } else {
    p.x += v * kStep * std::cos(th);
    p.y += v * kStep * std::sin(th);
  }
  p.heading = std::remainder(th + dth, 2 * M_PI);
  p.v = v;
  p.w = w;
}

}  // namespace fovea::sim
