#pragma once
// Pan-tilt unit dynamics on a fixed 1 ms step grid: per axis, a position command is reached along
// a trapezoidal speed profile under the axis's speed and acceleration limits; a speed command runs
// at that speed and brakes in time to stop at the position limit. Targets beyond a limit are clamped
// and reported (`at_limit`). A relative command moves from the last target (after a speed
// command: from the current position). Like the base, deterministic whatever the query pattern.

#include <cstdint>

#include "engine/types.hpp"
#include "robot/robot_description.hpp"

namespace fovea::sim {

class PtuDynamics {
 public:
  static constexpr double kStep = 1e-3;  // s

  PtuDynamics(const fovea::PtuAxisLimits& pan, const fovea::PtuAxisLimits& tilt, double pan0, double tilt0);

  void command(const PtuCmd& cmd, double t);  // integrates up to t first
  void advance_to(double t);
  PtuState state() const;
  double time() const { return static_cast<double>(steps_) * kStep; }

 private:
  struct Axis {
    fovea::PtuAxisLimits lim;
    double pos = 0, vel = 0;
    double target = 0;  // position mode
    double speed = 0;   // velocity mode
    bool velocity_mode = false;
    bool at_limit = false;
    void set(PtuCmd::Mode mode, double value);
    void step(double dt);
  };
  Axis pan_, tilt_;
  int64_t steps_ = 0;
};

}  // namespace fovea::sim
