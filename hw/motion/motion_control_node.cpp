#include "hw/motion/motion_control_node.hpp"

#include <cmath>

#include "hw/motion/goal_json.hpp"

namespace fovea::hw {

NodeSpec MotionControl::spec() {
  ParamSpec footprint{"footprint", ParamType::any_json, "robot", {}, {}, {},
                      "\"robot\", a radius (m) or a polygon [[x, y], ...] in the base frame", true};
  ParamSpec goal{"goal", ParamType::any_json, json::object(), {}, {}, {},
                 "a goal {\"kind\": \"point\", \"x\", \"y\"} or {\"kind\": \"relative\", \"heading\", \"distance\"}, "
                 "optional keep_distance, max_speed; {} = none",
                 true};
  return SpecBuilder("motion.control", "laser scan + odometry + goal → collision-free v/w (global dynamic window)")
      .input(kScan, "scan", InputMode::trigger, "laser sweep; the node runs once per scan")
      .input(kGoal, "goal", InputMode::latest, "where to go: each new packet is a new goal", true)
      .input(kOdom, "odom", InputMode::latest, "odometry pose and measured speeds", true)
      .output(kCmd, "cmd", "v/w for the base; zero while idle, reached, without path or blocked")
      .path("robot", "", "robot description: footprint radius, limits, laser mount (\"\" = built-in defaults)")
      .param(footprint)
      .param(goal)
      .number("keep_distance", 0, 0, 20, "stop this far from goals that do not set their own (m)", true)
      .number("max_speed", 0, 0, 5, "forward speed cap below the robot's (m/s); 0 = none", true)
      .number("goal_tolerance", 0.1, 0.01, 5, "reached within this of the keep distance (m)", true)
      .number("clearance", 0.1, 0, 1, "kept between footprint and obstacles by planned arcs (m)", true)
      .number("safety_distance", 0.05, 0, 1, "an obstacle nearer than this stops the robot (m)", true)
      .number("no_path_after", 8, 0.5, 600, "seconds without progress before motion.no_path", true)
      .number("horizon", 2, 0.5, 10, "seconds simulated ahead per candidate arc")
      .number("cell", 0.05, 0.01, 0.5, "resolution of the accumulated map (m)")
      .event("goal.reached", {"x", "y", "distance", "keep_distance"}, "the robot stopped at the goal")
      .event("motion.no_path", {"reason", "x", "y", "distance"},
             "no way to the goal: \"no way in the map\", \"the goal lies in an obstacle\", \"no progress\", "
             "\"the goal lies beyond the map's extent\"")
      .event("motion.blocked", {"distance", "x", "y"},
             "an obstacle inside the safety distance (x, y in the base frame); stopped until clear");
}

MotionControl::Settings MotionControl::read(const Params& p) const {
  Settings s;
  PlannerConfig& c = s.planner;
  c.limits = robot_.base;
  c.laser_x = robot_.laser.mount.xyz.x();
  c.laser_y = robot_.laser.mount.xyz.y();
  c.laser_yaw = robot_.laser.mount.rpy.z();
  c.period = 1.0 / robot_.laser.rate;
  try {
    c.footprint = Footprint::from_json(p.at("footprint"), robot_.footprint_radius);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("footprint: ") + e.what());
  }
  try {
    (void)goal_from_json(p.at("goal"));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("goal: ") + e.what());
  }
  c.clearance = p.get<double>("clearance");
  c.safety_distance = p.get<double>("safety_distance");
  if (c.clearance < c.safety_distance)
    throw ConfigError("clearance (" + std::to_string(c.clearance) + " m) must be at least safety_distance (" +
                      std::to_string(c.safety_distance) + " m): planned arcs keep more room than the stop needs");
  c.goal_tolerance = p.get<double>("goal_tolerance");
  c.no_path_after = p.get<double>("no_path_after");
  c.horizon = p.get<double>("horizon");
  c.cell = p.get<double>("cell");
  s.keep_distance = p.get<double>("keep_distance");
  s.max_speed = p.get<double>("max_speed");
  return s;
}

void MotionControl::configure(const Params& p) {
  robot_ = RobotDescription{};
  if (auto path = p.get<std::string>("robot"); !path.empty()) {
    Diagnostics errors = load_robot_description(path, robot_);
    if (!errors.empty()) {
      std::string all = "robot: cannot use the robot description";
      for (const auto& e : errors) all += "\n  " + format(e);
      throw ConfigError(all);
    }
  }
  settings_ = read(p);
  planner_.emplace(settings_.planner);
  goal_param_ = p.at("goal");
  param_goal_.reset();
  if (!goal_param_.empty()) param_goal_ = goal_param_;
  goal_packet_ = {};
  raw_goal_.reset();
  reported_ = MotionStatus::idle;
}

void MotionControl::update(const Params& p) {
  Settings s = read(p);  // throws before anything changes
  bool new_limits = s.keep_distance != settings_.keep_distance || s.max_speed != settings_.max_speed;
  settings_ = s;
  planner_->reconfigure(s.planner);
  if (new_limits && raw_goal_) planner_->set_goal(to_odom(raw_goal_->first, raw_goal_->second));
  if (p.at("goal") != goal_param_) {
    goal_param_ = p.at("goal");
    param_goal_ = goal_param_;
  }
  reported_ = planner_->status();
}

MotionGoal MotionControl::to_odom(const Goal& g, const BasePose& at) const {
  MotionGoal m;
  if (g.kind == Goal::Kind::point) m.point = {g.x, g.y};
  else
    m.point = {at.x + g.distance * std::cos(at.heading + g.heading), at.y + g.distance * std::sin(at.heading + g.heading)};
  m.keep_distance = g.keep_distance.value_or(settings_.keep_distance);
  m.max_speed = g.max_speed.value_or(INFINITY);
  if (settings_.max_speed > 0) m.max_speed = std::min(m.max_speed, settings_.max_speed);
  return m;
}

void MotionControl::process(Context& ctx) {
  const Scan* scan = ctx.in(kScan);
  const BasePose* odom = ctx.in(kOdom);
  // Where the scan was taken: its wave's base pose, else the latest odometry.
  std::optional<BasePose> pose;
  if (const Pose& wp = ctx.wave().pose; wp.x && wp.y && wp.heading) {
    BasePose b;
    b.x = *wp.x, b.y = *wp.y, b.heading = *wp.heading;
    if (odom) b.v = odom->v, b.w = odom->w;
    pose = b;
  } else if (odom) {
    pose = *odom;
  }
  if (!scan || !pose) {  // nothing to plan with yet: stand still
    ctx.out(kCmd, Twist{});
    return;
  }
  auto set = [&](const Goal& g, const BasePose& at, bool retry) {
    raw_goal_ = {g, at};
    planner_->set_goal(to_odom(g, at), retry);
    reported_ = planner_->status();
  };
  if (param_goal_) {
    if (auto g = goal_from_json(*param_goal_)) set(*g, *pose, true);  // validated in configure/update
    else {
      planner_->clear_goal();
      raw_goal_.reset();
      reported_ = MotionStatus::idle;
    }
    param_goal_.reset();
  }
  if (const Goal* g = ctx.in(kGoal); g && ctx.packet(kGoal.index).identity() != goal_packet_.identity()) {
    goal_packet_ = ctx.packet(kGoal.index);  // held, so its address cannot come back as a new packet
    BasePose at = *pose;
    if (const Pose& cp = goal_packet_.meta().pose; cp.x && cp.y && cp.heading)
      at.x = *cp.x, at.y = *cp.y, at.heading = *cp.heading;
    set(*g, at, false);
  }
  MotionDecision d = planner_->step(*scan, *pose, ctx.wave().stamp);
  report(ctx, d, *pose);
  ctx.out(kCmd, d.cmd);
}

void MotionControl::report(Context& ctx, const MotionDecision& d, const BasePose& pose) {
  if (d.status == reported_) return;
  reported_ = d.status;
  const auto& g = planner_->goal();
  if (!g) return;
  double distance = std::hypot(g->point.x() - pose.x, g->point.y() - pose.y);
  switch (d.status) {
    case MotionStatus::reached:
      ctx.emit("goal.reached",
               {{"x", g->point.x()}, {"y", g->point.y()}, {"distance", distance}, {"keep_distance", g->keep_distance}});
      break;
    case MotionStatus::no_path:
      ctx.emit("motion.no_path", {{"reason", d.reason}, {"x", g->point.x()}, {"y", g->point.y()}, {"distance", distance}});
      break;
    case MotionStatus::blocked:
      ctx.emit("motion.blocked", {{"distance", d.clearance}, {"x", d.nearest.x()}, {"y", d.nearest.y()}});
      break;
    default: break;
  }
}

}  // namespace fovea::hw
