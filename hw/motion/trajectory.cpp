#include "hw/motion/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace fovea::hw {

void arc_pose(double v, double w, double t, double& x, double& y, double& heading) {
  heading = w * t;
  if (std::abs(w) > 1e-9) {
    x = v / w * std::sin(heading);
    y = v / w * (1 - std::cos(heading));
  } else {
    x = v * t;
    y = 0;
  }
}

Rollout roll_out(const Footprint& fp, const Obstacles& obs, double v, double w, const RolloutLimits& lim) {
  // Steps of at most 5 cm and 0.05 rad: a point cannot slip between two checked poses.
  int n = static_cast<int>(std::ceil(std::max({std::abs(v) * lim.horizon / 0.05, std::abs(w) * lim.horizon / 0.05, 4.0})));
  n = std::min(n, 80);
  double dt = lim.horizon / n;
  double reach = fp.circumscribed_radius() + lim.clearance_cap;
  Rollout r;
  r.clearance = lim.clearance_cap;
  r.hit_time = lim.horizon;
  double x = 0, y = 0, th = 0;
  bool touched = false;
  for (int k = 0; k <= n; ++k) {
    double t = k * dt;
    arc_pose(v, w, t, x, y, th);
    double c = std::cos(th), s = std::sin(th);
    bool hit = false;
    for (size_t i = 0; i < obs.size() && !hit; ++i) {
      double dx = obs.x[i] - x, dy = obs.y[i] - y;
      if (dx * dx + dy * dy > reach * reach) continue;
      double d = fp.distance({c * dx + s * dy, -s * dx + c * dy});  // the point in the pose's frame
      if (d < obs.keep[i]) hit = true;
      else r.clearance = std::min(r.clearance, d);
    }
    if (hit) {
      r.hit_time = t;
      touched = true;
      break;
    }
    r.x = x, r.y = y, r.heading = th, r.end_time = t;
  }
  double brake = std::max(std::abs(v) / lim.max_acc, std::abs(w) / lim.max_alpha);
  r.admissible = !touched || r.hit_time > lim.react + brake / 2;
  if (touched) r.clearance = 0;  // it would touch later: the worst clearance
  return r;
}

}  // namespace fovea::hw
