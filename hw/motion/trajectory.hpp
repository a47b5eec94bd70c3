#pragma once
// One candidate of the dynamic window: the arc a differential-drive base follows holding (v, w)
// for the horizon, checked against obstacle points for the footprint (Fox, Burgard, Thrun, "The
// Dynamic Window Approach to Collision Avoidance", 1997: circular trajectories, admissible when
// the robot can still brake before the first contact).

#include <vector>

#include "hw/motion/footprint.hpp"

namespace fovea::hw {

// Obstacle points in the base frame at the start of the trajectory, each with the clearance it
// must keep: `keep` (the planner's clearance), or less for a point already nearer than that, so
// that a robot inside its clearance may still move away or turn, but never closer.
struct Obstacles {
  std::vector<double> x, y, keep;
  void add(double px, double py, double keep_m) {
    x.push_back(px);
    y.push_back(py);
    keep.push_back(keep_m);
  }
  size_t size() const { return x.size(); }
};

struct Rollout {
  bool admissible = false;
  double hit_time = 0;      // s to the first point inside its clearance; the horizon when none
  double clearance = 0;     // least footprint distance along the arc until hit_time, capped
  double x = 0, y = 0;      // the last pose before hit_time (the end pose without a hit), base frame
  double heading = 0;
  double end_time = 0;      // s to that pose
};

// The pose after t seconds on the arc (v, w) from the origin, heading 0.
void arc_pose(double v, double w, double t, double& x, double& y, double& heading);

struct RolloutLimits {
  double horizon = 2;         // s
  double react = 0.2;         // s the command holds before the next one can brake (a control period)
  double max_acc = 0.8, max_alpha = 2;
  double clearance_cap = 0.5;  // m: farther obstacles do not change the score
};

// Admissible when the first contact comes later than the reaction time plus half the time to
// brake along the same arc (v and w falling together keep the curvature; the distance under
// constant deceleration is half that at full speed).
Rollout roll_out(const Footprint& fp, const Obstacles& obs, double v, double w, const RolloutLimits& lim);

}  // namespace fovea::hw
