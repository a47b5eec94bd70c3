#include "hw/motion/dynamic_window.hpp"

#include <algorithm>
#include <cmath>

namespace fovea::hw {

namespace {

using Vec2 = Eigen::Vector2d;

constexpr double kRearm = 0.5;           // m a no-path goal must move to be tried again
constexpr double kProgressStep = 0.05;   // m of navigation cost that count as progress
constexpr double kGoalMoved = 0.25;      // m: a goal that moved this far restarts the progress clock
constexpr double kMapChanged = 0.5;      // m: the way got this much longer (the map learned something)
constexpr double kBlockedRelease = 0.02; // m beyond the safety distance before a blocked robot goes on
constexpr double kMemory = 1.0;          // m beyond the footprint: remembered points behind the laser
constexpr double kSearchSpeed = 1.0;     // rad/s at most, turning on the spot to look around
constexpr double kSlowClearance = 0.6;  // m of clearance below which the speed falls ...
constexpr double kSlowest = 0.3;        // ... to this fraction at contact
constexpr int kSpeeds = 6, kTurns = 15;  // samples of the dynamic window

double wrap(double a) { return std::remainder(a, 2 * M_PI); }

Vec2 to_odom(const BasePose& p, double bx, double by) {
  double c = std::cos(p.heading), s = std::sin(p.heading);
  return {p.x + c * bx - s * by, p.y + s * bx + c * by};
}

}  // namespace

const char* to_string(MotionStatus s) {
  switch (s) {
    case MotionStatus::idle: return "idle";
    case MotionStatus::moving: return "moving";
    case MotionStatus::searching: return "searching";
    case MotionStatus::reached: return "reached";
    case MotionStatus::no_path: return "no_path";
    case MotionStatus::blocked: return "blocked";
  }
  return "?";
}

DynamicWindow::DynamicWindow(PlannerConfig config) : c_(std::move(config)), grid_(c_.cell) {}

void DynamicWindow::reconfigure(const PlannerConfig& config) {
  bool new_shape = !(config.footprint == c_.footprint);
  if (config.cell != c_.cell) grid_ = NavGrid(config.cell);
  c_ = config;
  if (new_shape && status_ == MotionStatus::no_path) {  // the new shape may pass where the old could not
    status_ = MotionStatus::moving;
    fresh_ = true;
  }
}

void DynamicWindow::set_goal(const MotionGoal& goal, bool retry) {
  bool first = !goal_;
  goal_ = goal;
  if (status_ == MotionStatus::no_path && !retry && (goal.point - failed_at_).norm() <= kRearm) return;
  if (first || retry || status_ == MotionStatus::no_path || status_ == MotionStatus::idle) {
    fresh_ = true;
    searching_ = false;
    if (status_ != MotionStatus::blocked) status_ = MotionStatus::moving;
  }
}

void DynamicWindow::clear_goal() {
  goal_.reset();
  status_ = MotionStatus::idle;
  searching_ = false;
}

void DynamicWindow::scan_points(const Scan& scan, const BasePose& pose) {
  points_.clear(), ends_.clear(), hit_.clear();
  double cy = std::cos(c_.laser_yaw), sy = std::sin(c_.laser_yaw);
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    double r = scan.ranges[i], a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    if (std::isnan(r) || r < scan.range_min) continue;  // no reading
    bool hit = std::isfinite(r) && r <= scan.range_max;
    double range = hit ? r : scan.range_max;
    double lx = range * std::cos(a), ly = range * std::sin(a);
    double bx = c_.laser_x + cy * lx - sy * ly, by = c_.laser_y + sy * lx + cy * ly;
    if (hit) points_.emplace_back(bx, by);
    ends_.push_back(to_odom(pose, bx, by));
    hit_.push_back(hit ? 1 : 0);
  }
}

void DynamicWindow::gather_obstacles(const BasePose& pose) {
  obstacles_ = {};
  const Footprint& fp = c_.footprint;
  double reach = c_.limits.max_v * c_.horizon + fp.circumscribed_radius() + 0.5;
  auto add = [&](const Vec2& b, double keep) {
    if (b.norm() > reach) return;
    // A point already inside the clearance may not come closer, but does not forbid every move.
    obstacles_.add(b.x(), b.y(), std::min(keep, fp.distance(b) - 1e-6));
  };
  for (const auto& p : points_) add(p, c_.clearance);
  // Remembered obstacles the laser cannot see now (beside and behind the robot), for turns.
  std::vector<Vec2> near;
  grid_.occupied_near({pose.x, pose.y}, fp.circumscribed_radius() + kMemory, near);
  double c = std::cos(pose.heading), s = std::sin(pose.heading);
  for (const auto& q : near) {
    Vec2 d = q - Vec2(pose.x, pose.y);
    Vec2 b(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    Vec2 l = b - Vec2(c_.laser_x, c_.laser_y);
    double a = wrap(std::atan2(l.y(), l.x()) - c_.laser_yaw);
    if (a >= fov_min_ && a <= fov_max_) continue;  // the current scan tells the truth there
    add(b, std::max(0.0, c_.clearance - grid_.cell() * M_SQRT1_2));  // a cell centre, not the surface
  }
}

void DynamicWindow::reset_progress(double t, double cost) {
  best_cost_ = cost;
  progress_t_ = t;
  progress_goal_ = goal_->point;
  fresh_ = false;
  status_ = MotionStatus::moving;
}

MotionDecision DynamicWindow::step(const Scan& scan, const BasePose& pose, double t) {
  double dt = std::isfinite(last_t_) ? std::clamp(t - last_t_, 0.02, 0.5) : c_.period;
  last_t_ = t;
  fov_min_ = scan.angle_min;
  fov_max_ = scan.angle_min + scan.angle_increment * static_cast<double>(std::max<size_t>(scan.ranges.size(), 1) - 1);
  scan_points(scan, pose);
  grid_.add_scan(to_odom(pose, c_.laser_x, c_.laser_y), ends_, hit_);
  Vec2 pos(pose.x, pose.y);
  grid_.include(pos, c_.footprint.circumscribed_radius() + 1);

  MotionDecision d;
  for (const auto& p : points_) {
    double dist = c_.footprint.distance(p);
    if (dist < d.clearance) d.clearance = dist, d.nearest = p;
  }
  auto stop = [&](MotionStatus s, std::string reason = {}) {
    status_ = s;
    d.status = s;
    d.reason = std::move(reason);
    d.cmd = {};
    return d;
  };
  if (!goal_) return stop(MotionStatus::idle);
  const MotionGoal& g = *goal_;
  d.remaining = (g.point - pos).norm() - g.keep_distance;
  double reach = g.keep_distance + c_.goal_tolerance;
  if (status_ == MotionStatus::no_path) return stop(MotionStatus::no_path, no_path_reason_);
  auto no_path = [&](std::string reason) {
    failed_at_ = g.point;
    no_path_reason_ = reason;
    searching_ = false;
    return stop(MotionStatus::no_path, std::move(reason));
  };
  if (!grid_.include(g.point, reach + 1)) return no_path("the goal lies beyond the map's extent");
  double tolerance = c_.goal_tolerance * (status_ == MotionStatus::reached ? 2 : 1);  // hysteresis
  if (d.remaining <= tolerance) return stop(MotionStatus::reached);
  double safety = c_.safety_distance + (status_ == MotionStatus::blocked ? kBlockedRelease : 0);
  if (d.clearance < safety) return stop(MotionStatus::blocked);
  bool restart = fresh_ || status_ == MotionStatus::reached || status_ == MotionStatus::blocked ||
                 status_ == MotionStatus::idle;

  double soft = std::max(lethal() + 0.3, c_.footprint.circumscribed_radius() + c_.clearance + 0.1);
  bool region = grid_.plan(g.point, reach, lethal(), soft);
  double cost = region ? grid_.cost_at(pos) : INFINITY;
  gather_obstacles(pose);
  if (!std::isfinite(cost)) {
    // No way in the map: turn on the spot to look around (a person who stood in the doorway may
    // have left, the laser sees what lay behind), for one full turn at most.
    if (!searching_ || restart) {
      searching_ = true;
      fresh_ = false;
      search_t_ = t;
      turned_ = 0;
      last_heading_ = pose.heading;
      // Keep turning the way the robot already turns; from standstill, towards the goal first.
      Vec2 to = g.point - pos;
      double side = std::abs(pose.w) > 0.1 ? pose.w : wrap(std::atan2(to.y(), to.x()) - pose.heading);
      search_dir_ = side >= 0 ? 1 : -1;
    }
    turned_ += std::abs(wrap(pose.heading - last_heading_));
    last_heading_ = pose.heading;
    if (turned_ >= 2 * M_PI - 0.05 || t - search_t_ >= c_.no_path_after)
      return no_path(region ? "no way in the map" : "the goal lies in an obstacle");
    status_ = d.status = MotionStatus::searching;
    d.cmd = search_turn(pose, dt);
    return d;
  }
  if (restart || searching_) {
    searching_ = false;
    reset_progress(t, cost);
  } else if ((g.point - progress_goal_).norm() > kGoalMoved || cost > best_cost_ + kMapChanged) {
    reset_progress(t, cost);
  } else if (cost < best_cost_ - kProgressStep) {
    best_cost_ = cost;
    progress_t_ = t;
  }
  if (t - progress_t_ > c_.no_path_after) return no_path("no progress");
  status_ = d.status = MotionStatus::moving;
  d.cmd = choose(pose, d.remaining, cost, dt, d);
  return d;
}

Twist DynamicWindow::search_turn(const BasePose& pose, double dt) {
  const BaseLimits& L = c_.limits;
  RolloutLimits lim{c_.horizon, dt, L.max_acc, L.max_alpha, 0.5};
  double want = std::clamp(pose.w + search_dir_ * L.max_alpha * dt, -std::min(L.max_w, kSearchSpeed),
                           std::min(L.max_w, kSearchSpeed));
  for (double f : {1.0, 0.5, 0.25})
    if (roll_out(c_.footprint, obstacles_, 0, want * f, lim).admissible) return {0, want * f};
  return {};
}

Twist DynamicWindow::choose(const BasePose& pose, double remaining, double cost, double dt, MotionDecision& d) {
  const BaseLimits& L = c_.limits;
  const MotionGoal& g = *goal_;
  Vec2 pos(pose.x, pose.y);
  // Speed that still stops at the goal distance minus the keep distance (braking at half the
  // base's deceleration), lower while the way ahead lies off the robot's heading.
  double cap = std::min({L.max_v, g.max_speed, std::sqrt(L.max_acc * std::max(0.0, remaining))});
  // Slower near obstacles (a door, a post passed closely): full speed from kSlowClearance on.
  cap *= std::clamp(d.clearance / kSlowClearance, kSlowest, 1.0);
  if (auto ahead = grid_.carrot(pos, 1.0)) {
    Vec2 to = *ahead - pos;
    if (to.norm() > 1e-6) cap *= std::max(0.0, std::cos(wrap(std::atan2(to.y(), to.x()) - pose.heading)));
  }
  double v_lo = std::max(0.0, pose.v - L.max_acc * dt);
  double v_hi = std::max(v_lo, std::min({L.max_v, pose.v + L.max_acc * dt, cap}));
  double w_lo = std::max(-L.max_w, pose.w - L.max_alpha * dt), w_hi = std::min(L.max_w, pose.w + L.max_alpha * dt);
  std::vector<double> ws;
  for (int k = 0; k < kTurns; ++k) ws.push_back(w_lo + (w_hi - w_lo) * k / (kTurns - 1));
  if (w_lo < 0 && w_hi > 0) ws.push_back(0);
  RolloutLimits lim{c_.horizon, dt, L.max_acc, L.max_alpha, 0.5};
  double best = -INFINITY;
  Twist out{};
  for (int i = 0; i < kSpeeds; ++i) {
    double v = v_lo + (v_hi - v_lo) * i / (kSpeeds - 1);
    if (i > 0 && v_hi - v_lo < 1e-9) break;
    // Look no farther than the goal: the robot means to stop there, so what lies beyond (the
    // person it follows) neither blocks nor scores the arc, as long as it can still brake safely.
    for (double w : ws) {
      RolloutLimits to_goal = lim;
      if (v > 1e-6) {
        double brake = std::max(v / L.max_acc, std::abs(w) / L.max_alpha);
        double least = std::min(c_.horizon, dt + brake / 2 + 0.1);
        to_goal.horizon = std::clamp((remaining + c_.goal_tolerance) / v, least, c_.horizon);
      }
      Rollout r = roll_out(c_.footprint, obstacles_, v, w, to_goal);
      if (!r.admissible) continue;
      ++d.admissible;
      // Progress: the navigation cost gained by the best point of the arc, less what the arc
      // pays near obstacles to get there. An arc that cuts a corner past a post does not get
      // there for free; one that passes through the goal region is not blamed for running on
      // beyond it within the horizon (the speed cap stops the robot there).
      double via = cost, along = 0;
      bool reaches = false;  // some pose of the arc lies in the goal region
      double arrival = 0;    // heading error towards the goal point where it enters the region
      int m = static_cast<int>(std::ceil(v * r.end_time / 0.1));
      for (int k = 1; k <= m; ++k) {
        double ax, ay, ah;
        arc_pose(v, w, r.end_time * k / m, ax, ay, ah);
        Vec2 at = to_odom(pose, ax, ay);
        along += grid_.penalty_at(at) * v * r.end_time / m;
        double c = grid_.cost_at(at);
        via = std::min(via, c + along);
        if (c <= 0 && !reaches) {
          reaches = true;
          Vec2 to = g.point - at;
          arrival = to.norm() > 1e-6 ? std::abs(wrap(std::atan2(to.y(), to.x()) - pose.heading - ah)) : 0;
        }
      }
      double progress = (cost - via) / (L.max_v * c_.horizon);
      // Heading: towards the way on from the arc's end, half a metre down the navigation
      // function; for an arc that arrives, towards the goal itself where it arrives (face the
      // person it follows).
      Vec2 end = to_odom(pose, r.x, r.y);
      double end_heading = pose.heading + r.heading, heading = 1 - arrival / M_PI;
      if (!reaches && grid_.cost_at(end) > 0) {
        auto ahead = grid_.carrot(end, 0.5);
        Vec2 to = ahead ? Vec2(*ahead - end) : Vec2::Zero();
        heading = to.norm() > 1e-6 ? 1 - std::abs(wrap(std::atan2(to.y(), to.x()) - end_heading)) / M_PI : 0;
      }
      double velocity = cap > 1e-6 ? std::min(1.0, v / cap) : 0;
      double score = 1.0 * progress + 0.8 * heading + 0.2 * r.clearance / lim.clearance_cap + 0.2 * velocity;
      if (score > best + 1e-12) best = score, out = {v, w};
    }
  }
  return out;  // nothing admissible: stop (the base brakes under its limits)
}

}  // namespace fovea::hw
