#pragma once
// Motion control's planner, a pure deterministic class: laser scan + odometry pose + goal point →
// a collision-free (v, w) for the next control period, and whether the goal is reached, has no
// path, or an obstacle blocks the robot. docs/motion-control.md describes it in full.
//
// Two layers (the "global dynamic window" of Brock and Khatib, ICRA 1999):
// * global: a NavGrid accumulated from the scans; its navigation function (path cost to the goal
//   around what the laser has seen, cells nearer than the footprint's half width + the safety
//   distance to an obstacle forbidden) tells which way leads to the goal;
// * local: the dynamic window of (v, w) reachable in one control period under the acceleration
//   limits, each simulated as an arc over the horizon against the current scan's points (and
//   remembered points outside the laser's field of view) with the exact footprint; the admissible
//   ones (the robot can still brake before contact) are scored
//     1.0·progress (navigation cost gained) + 0.8·heading (to the path ahead of the arc's end)
//     + 0.2·clearance + 0.2·velocity,
//   the speed capped by what lets the base stop at the goal distance minus the keep distance.
//
// Statuses (see MotionStatus): `blocked` when a scan point is nearer than the safety distance to
// the footprint now (stop; resumes by itself once the clearance is back); `no_path` when (a) the
// grid has no way to the goal and a search turn on the spot (a full turn, at most no_path_after
// seconds) found none, or (b) the grid has a way but for no_path_after seconds no admissible
// trajectory brought the robot closer along it (a gap the grid deems wide enough that the exact
// footprint cannot pass). A goal that had no path is tried again when it moves by more than
// 0.5 m, when retried explicitly, or when the footprint changes.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/types.hpp"
#include "hw/motion/footprint.hpp"
#include "hw/motion/nav_grid.hpp"
#include "hw/motion/trajectory.hpp"
#include "robot/robot_description.hpp"

namespace fovea::hw {

struct PlannerConfig {
  BaseLimits limits;
  double laser_x = 0, laser_y = 0, laser_yaw = 0;  // laser mount in the base frame (m, rad)
  Footprint footprint = Footprint::circle(0.27);
  double clearance = 0.10;        // m kept between the footprint and obstacles by planned arcs
  double safety_distance = 0.05;  // m: an obstacle nearer than this blocks the robot
  double goal_tolerance = 0.10;   // m
  double horizon = 2.0;           // s simulated per candidate
  double no_path_after = 8.0;     // s without progress before no_path
  double cell = 0.05;             // m, grid resolution
  double period = 0.2;            // s between scans, until two stamps tell
};

// A goal in the odometry frame.
struct MotionGoal {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double keep_distance = 0;  // stop this far from the point (m)
  double max_speed = INFINITY;
};

enum class MotionStatus { idle, moving, searching, reached, no_path, blocked };
const char* to_string(MotionStatus s);

struct MotionDecision {
  Twist cmd;
  MotionStatus status = MotionStatus::idle;
  double remaining = 0;        // m to the goal minus the keep distance
  double clearance = INFINITY; // m between the footprint and the nearest scan point now
  Eigen::Vector2d nearest = Eigen::Vector2d::Zero();  // that point, base frame
  std::string reason;          // no_path: "no way in the map", "the goal lies in an obstacle",
                               // "no progress" or "the goal lies beyond the map's extent"
  int admissible = 0;          // candidates that passed the collision check
};

class DynamicWindow {
 public:
  explicit DynamicWindow(PlannerConfig config);

  const PlannerConfig& config() const { return c_; }
  // New settings that keep the map and the goal; a changed footprint retries a goal without path.
  void reconfigure(const PlannerConfig& config);
  // A new or updated goal. A reached or no-path goal stays so unless `retry` or it moved > 0.5 m.
  void set_goal(const MotionGoal& goal, bool retry = false);
  void clear_goal();
  const std::optional<MotionGoal>& goal() const { return goal_; }

  // One control period: the scan taken at `pose` (odometry, with its measured v and w) at time t.
  MotionDecision step(const Scan& scan, const BasePose& pose, double t);

  const NavGrid& grid() const { return grid_; }
  MotionStatus status() const { return status_; }

 private:
  void scan_points(const Scan& scan, const BasePose& pose);
  void gather_obstacles(const BasePose& pose);
  // The grid forbids the footprint's centre where the lane it sweeps driving straight would come
  // nearer than the safety distance to an obstacle: a gap narrower than that is no way at all.
  // Whether the exact footprint passes a wider gap with its clearance is the local layer's job.
  double lethal() const { return c_.footprint.half_width() + c_.safety_distance; }
  Twist choose(const BasePose& pose, double remaining, double cost, double dt, MotionDecision& d);
  Twist search_turn(const BasePose& pose, double dt);
  void reset_progress(double t, double cost);

  PlannerConfig c_;
  NavGrid grid_;
  std::optional<MotionGoal> goal_;
  MotionStatus status_ = MotionStatus::idle;
  Eigen::Vector2d failed_at_ = Eigen::Vector2d::Zero();  // the goal that had no path
  std::string no_path_reason_;
  // This scan: points in the base frame; beam ends in odometry for the grid.
  std::vector<Eigen::Vector2d> points_, ends_;
  std::vector<uint8_t> hit_;
  Obstacles obstacles_;
  double fov_min_ = 0, fov_max_ = 0;  // the laser's field of view (rad, laser frame)
  double last_t_ = NAN;
  // Progress: the best navigation cost since `progress_t_`, for the goal as it was then.
  bool fresh_ = true;
  double best_cost_ = INFINITY, progress_t_ = 0;
  Eigen::Vector2d progress_goal_ = Eigen::Vector2d::Zero();
  // Search turn on the spot while the grid has no way.
  bool searching_ = false;
  double search_t_ = 0, turned_ = 0, last_heading_ = 0, search_dir_ = 1;
};

}  // namespace fovea::hw
