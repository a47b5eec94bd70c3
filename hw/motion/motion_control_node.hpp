#pragma once
// motion.control — drives the base towards a goal without collision: laser scan + odometry +
// goal → v/w, once per scan (a global dynamic window, hw/motion/dynamic_window.hpp;
// docs/motion-control.md). The speed follows the distance left to the goal minus the keep
// distance (person following: keep a set distance).
//
// Inputs:   scan (scan, trigger)  one laser sweep; the node runs once per scan. Its wave's base
//                  pose (when the laser stamps one) places it, else the latest odometry
//           goal (goal, latest, optional)  a new packet is a new goal; a relative goal is taken
//                  from the robot's pose at the packet's capture (its wave's base pose), else
//                  from the pose when the node first reads it
//           odom (base_pose, latest, optional)  odometry pose and measured speeds
// Outputs:  cmd (twist)  on every scan: the command, or v = w = 0 while there is no goal, it is
//                  reached, has no path or the robot is blocked, or no pose is known yet. The
//                  base's command deadline is thus fed while the node runs; when the node goes
//                  (a behaviour switch, a failure) the deadline stops the base.
// Params:   robot (path, default "")  robot description (graphs/robots/b21.json): footprint
//                  radius, velocity and acceleration limits, laser mount; "" = built-in defaults
//                  (0.27 m, 0.8 m/s, 1.5 rad/s, laser at the base origin)
//           footprint (json, dynamic, default "robot")  "robot", a radius (m) or a polygon
//                  [[x, y], ...] in the base frame: the robot carrying an object has a new shape
//           goal (json, dynamic, default {})  a goal in the JSON form of the `goal` type, for
//                  graphs and control requests without a goal source; a changed value is a new
//                  goal, tried afresh ({} clears it: set {} and the goal again to retry the same
//                  one). A goal packet arriving later wins.
//           keep_distance (m, dynamic, default 0)  for goals that do not set their own
//           max_speed (m/s, dynamic, default 0)  cap below the robot's own; 0 = none
//           goal_tolerance (m, dynamic, default 0.1)  reached within this of the keep distance
//           clearance (m, dynamic, default 0.1)  kept between footprint and obstacles when planning
//           safety_distance (m, dynamic, default 0.05)  an obstacle nearer stops the robot
//           no_path_after (s, dynamic, default 8)  time without progress before motion.no_path
//           horizon (s, default 2)  simulated ahead per candidate arc
//           cell (m, default 0.05)  resolution of the map the node accumulates
// Events:   goal.reached {x, y, distance, keep_distance}  once per goal (x, y in odometry)
//           motion.no_path {reason, x, y, distance}  "no way in the map", "no progress",
//                  "the goal lies in an obstacle" or "the goal lies beyond the map's extent"
//           motion.blocked {distance, x, y}  an obstacle at `distance` (m) from the footprint,
//                  at x, y in the base frame; the robot stops and goes on once it is clear

#include <optional>
#include <utility>

#include "engine/node.hpp"
#include "hw/motion/dynamic_window.hpp"

namespace fovea::hw {

class MotionControl final : public Node {
 public:
  static constexpr In<Scan> kScan{0};
  static constexpr In<Goal> kGoal{1};
  static constexpr In<BasePose> kOdom{2};
  static constexpr Out<Twist> kCmd{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void update(const Params& p) override;
  void process(Context& ctx) override;

 private:
  struct Settings {
    PlannerConfig planner;
    double keep_distance = 0, max_speed = 0;
  };
  Settings read(const Params& p) const;
  MotionGoal to_odom(const Goal& g, const BasePose& at) const;
  void report(Context& ctx, const MotionDecision& d, const BasePose& pose);

  RobotDescription robot_;
  Settings settings_;
  std::optional<DynamicWindow> planner_;
  json goal_param_;                 // the `goal` value last configured
  std::optional<json> param_goal_;  // a goal parameter set since the last scan, to apply
  Packet goal_packet_;                                   // the goal packet last taken
  std::optional<std::pair<Goal, BasePose>> raw_goal_;    // the current goal as given, and the pose it was taken at
  MotionStatus reported_ = MotionStatus::idle;
};

}  // namespace fovea::hw
