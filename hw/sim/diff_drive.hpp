#pragma once
// Differential-drive base kinematics on a fixed 1 ms step grid: a commanded twist (v, w) is capped
// to the base's speed limits and reached under its acceleration limits, the pose integrated exactly
// along the arc of each step. A command takes effect at the next step, so the trajectory depends
// only on the commands and their times, never on how often someone looks (deterministic).

#include <algorithm>
#include <cstdint>
#include <random>

#include "engine/types.hpp"
#include "robot/robot_description.hpp"

namespace fovea::sim {

class DiffDriveBase {
 public:
  static constexpr double kStep = 1e-3;  // s

  DiffDriveBase(const fovea::BaseLimits& limits, const BasePose& start, double odometry_noise = 0, uint64_t seed = 1);

  // Integrates up to time t (never backwards), then sets the command.
  void command(const Twist& cmd, double t);
  void advance_to(double t);
  // A blocked step (collision) stops the base: `blocked(pose)` is asked before each step is kept.
  template <class F>
  void advance_to(double t, F&& blocked);

  const BasePose& pose() const { return pose_; }      // true pose in the world
  const BasePose& odometry() const { return odom_; }  // what the wheels report
  Twist commanded() const { return cmd_; }
  double time() const { return static_cast<double>(steps_) * kStep; }
  bool collided() const { return collided_; }

 private:
  void step(BasePose& p, double v, double w) const;
  fovea::BaseLimits limits_;
  BasePose pose_, odom_;
  Twist cmd_;
  int64_t steps_ = 0;
  double odometry_noise_;
  std::mt19937_64 rng_;
  bool collided_ = false;
};

template <class F>
void DiffDriveBase::advance_to(double t, F&& blocked) {
  auto target = static_cast<int64_t>(t / kStep + 1e-6);
  for (; steps_ < target; ++steps_) {
    auto toward = [](double cur, double want, double dv) {
      return want > cur ? std::min(want, cur + dv) : std::max(want, cur - dv);
    };
    double v = toward(pose_.v, std::clamp(cmd_.v, -limits_.max_v, limits_.max_v), limits_.max_acc * kStep);
    double w = toward(pose_.w, std::clamp(cmd_.w, -limits_.max_w, limits_.max_w), limits_.max_alpha * kStep);
    BasePose next = pose_;
    step(next, v, w);
    if (blocked(next)) {
      pose_.v = pose_.w = odom_.v = odom_.w = 0;
      cmd_ = {};
      collided_ = true;
      continue;
    }
    pose_ = next;
    double ev = 1, ew = 1;
    if (odometry_noise_ > 0) {
      std::normal_distribution<double> n(0, odometry_noise_);
      ev += n(rng_);
      ew += n(rng_);
    }
    step(odom_, v * ev, w * ew);
    odom_.v = v;
    odom_.w = w;
  }
}

}  // namespace fovea::sim
