#include "hw/sim/ptu_dynamics.hpp"

#include <algorithm>
#include <cmath>

namespace fovea::sim {

PtuDynamics::PtuDynamics(const fovea::PtuAxisLimits& pan, const fovea::PtuAxisLimits& tilt, double pan0, double tilt0) {
  pan_.lim = pan;
  tilt_.lim = tilt;
  pan_.pos = pan_.target = std::clamp(pan0, pan.min, pan.max);
  tilt_.pos = tilt_.target = std::clamp(tilt0, tilt.min, tilt.max);
}

void PtuDynamics::Axis::set(PtuCmd::Mode mode, double value) {
  at_limit = false;
  if (mode == PtuCmd::Mode::velocity) {
    velocity_mode = true;
    speed = std::clamp(value, -lim.max_speed, lim.max_speed);
    return;
  }
  // Relative to the last target; after a speed command, to where the axis is.
  double want = mode == PtuCmd::Mode::relative ? (velocity_mode ? pos : target) + value : value;
  velocity_mode = false;
  target = std::clamp(want, lim.min, lim.max);
  at_limit = target != want;
}

namespace {
// The highest speed from which the axis stops within `dist` when it loses a·dt per step (speed is
// updated before position): dist = a·dt²·n(n+1)/2 for a speed of n·a·dt. The continuous
// sqrt(2·a·dist) brakes late on a discrete grid and arrives tens of milliseconds after time.
double stopping_speed(double dist, double a, double dt) {
  return a * dt * (std::sqrt(0.25 + 2 * std::max(0.0, dist) / (a * dt * dt)) - 0.5);
}
}  // namespace

void PtuDynamics::Axis::step(double dt) {
  double dv = lim.max_acc * dt;
  double want;
  if (velocity_mode) {
    want = speed;
    // Brake in time for the limit ahead.
    double room = speed > 0 ? lim.max - pos : pos - lim.min;
    double cap = std::min(stopping_speed(room, lim.max_acc, dt), std::max(0.0, room) / dt);
    want = std::clamp(want, -cap, cap);
  } else {
    double e = target - pos;
    // Fastest speed from which the axis still stops at the target, and no overshoot this step.
    double cap = std::min({lim.max_speed, stopping_speed(std::abs(e), lim.max_acc, dt), std::abs(e) / dt});
    want = std::copysign(cap, e);
  }
  vel = std::clamp(want, vel - dv, vel + dv);
  pos += vel * dt;
  // Rounding can carry the last braking step past a limit by an ulp: hold the position there and
  // let the speed run down at the acceleration limit.
  pos = std::clamp(pos, lim.min, lim.max);
  // Land exactly; the last a·dt of speed goes in the next step, within the acceleration limit.
  if (!velocity_mode && std::abs(target - pos) < 1e-12) pos = target;
}

void PtuDynamics::advance_to(double t) {
  auto target = static_cast<int64_t>(t / kStep + 1e-6);
  for (; steps_ < target; ++steps_) {
    pan_.step(kStep);
    tilt_.step(kStep);
  }
}

void PtuDynamics::command(const PtuCmd& cmd, double t) {
  advance_to(t);
  pan_.set(cmd.mode, cmd.pan);
  tilt_.set(cmd.mode, cmd.tilt);
}

PtuState PtuDynamics::state() const {
  PtuState s;
  s.pan = pan_.pos;
  s.tilt = tilt_.pos;
  s.pan_speed = pan_.vel;
  s.tilt_speed = tilt_.vel;
  s.moving = pan_.vel != 0 || tilt_.vel != 0;
  s.at_limit = pan_.at_limit || tilt_.at_limit;
  return s;
}

}  // namespace fovea::sim
