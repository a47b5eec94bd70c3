// Motion control on synthetic scans (the robot at the odometry origin, the laser at the base
// origin). The planner: straight to a goal in free space, a turn away from an obstacle ahead, a
// stop when something is inside the safety distance, the keep distance, the footprint's
// geometry. The node through the harness: standing still without goal or pose, relative goals
// taken at their capture pose, events once per occurrence, clear errors for bad parameters.
#include <cmath>

#include <gtest/gtest.h>

#include "hw/motion/dynamic_window.hpp"
#include "hw/motion/goal_json.hpp"
#include "tests/hw/hw_test_support.hpp"
#include "tests/hw/motion_test_support.hpp"
#include "tests/support/harness.hpp"

namespace fovea::testing {
namespace {

using hw::DynamicWindow;
using hw::Footprint;
using hw::MotionGoal;
using hw::MotionStatus;

hw::PlannerConfig config() {
  hw::PlannerConfig c;
  c.limits = {0.9, 1.6, 0.8, 2.0};
  c.footprint = Footprint::circle(0.265);
  return c;
}

MotionGoal goal_at(double x, double y, double keep = 0) {
  MotionGoal g;
  g.point = {x, y};
  g.keep_distance = keep;
  return g;
}

BasePose moving(double v, double w = 0) {
  BasePose p;
  p.v = v;
  p.w = w;
  return p;
}

TEST(Footprint, CircleAndPolygonDistances) {
  Footprint c = Footprint::circle(0.3);
  EXPECT_NEAR(c.distance({1, 0}), 0.7, 1e-12);
  EXPECT_NEAR(c.distance({0, 0.1}), -0.2, 1e-12);
  Footprint box = Footprint::from_json(json::parse("[[0.4, 0.6], [-0.3, 0.6], [-0.3, -0.6], [0.4, -0.6]]"), 0.265);
  EXPECT_NEAR(box.distance({1, 0}), 0.6, 1e-12);
  EXPECT_NEAR(box.distance({0, 0.5}), -0.1, 1e-12);
  EXPECT_NEAR(box.half_width(), 0.6, 1e-12);
  EXPECT_NEAR(box.circumscribed_radius(), std::hypot(0.4, 0.6), 1e-12);
  EXPECT_NEAR(Footprint::from_json("robot", 0.265).half_width(), 0.265, 1e-12);
  EXPECT_TRUE(Footprint::from_json(0.4, 0.265) == Footprint::circle(0.4));
}

TEST(Footprint, BadShapesSayWhatIsWrong) {
  auto message = [](const char* text) {
    try {
      Footprint::from_json(json::parse(text), 0.265);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("[[0, 1], [1, 0]]").find("at least three vertices"), std::string::npos);
  EXPECT_NE(message("[[1, 1], [2, 1], [2, 2], [1, 2]]").find("contain the base origin"), std::string::npos);
  EXPECT_NE(message("[[2, 1], [-1, -1], [1, -1], [-1, 1]]").find("edges cross"), std::string::npos);
  EXPECT_NE(message("[[1, 1], [2, \"x\"], [0, 2]]").find("vertex 1 must be [x, y]"), std::string::npos);
  EXPECT_NE(message("-0.2").find("radius > 0"), std::string::npos);
  EXPECT_NE(message("\"big\"").find("expected \"robot\""), std::string::npos);
}

TEST(Trajectory, AdmissibleOnlyWhenItCanBrakeBeforeContact) {
  Footprint fp = Footprint::circle(0.265);
  hw::Obstacles wall;
  for (double y = -2; y <= 2; y += 0.05) wall.add(1.0, y, 0.1);  // 1 m ahead, 0.1 m to keep
  hw::RolloutLimits lim;                                          // 2 s, react 0.2 s, 0.8 m/s², 2 rad/s²
  // 0.635 m to go: at 0.9 m/s that is 0.71 s, less than 0.2 s + half of the 1.1 s braking.
  hw::Rollout fast = hw::roll_out(fp, wall, 0.9, 0, lim);
  EXPECT_NEAR(fast.hit_time, 0.635 / 0.9, 0.03);
  EXPECT_FALSE(fast.admissible);
  hw::Rollout slow = hw::roll_out(fp, wall, 0.4, 0, lim);  // 1.6 s against 0.2 + 0.25 s
  EXPECT_TRUE(slow.admissible);
  EXPECT_EQ(slow.clearance, 0);  // it would touch within the horizon
  EXPECT_NEAR(slow.hit_time, 0.635 / 0.4, 0.13);  // checked every 5 cm
  EXPECT_LT(slow.end_time, slow.hit_time);        // the end pose is the last one clear of it
  EXPECT_NEAR(slow.x, 0.4 * slow.end_time, 1e-9);
  hw::Rollout turn = hw::roll_out(fp, wall, 0, 1.5, lim);  // a circle turns on the spot freely
  EXPECT_TRUE(turn.admissible);
  EXPECT_NEAR(turn.clearance, 0.5, 1e-9);  // capped
  // A point already inside the clearance: moving away is allowed, coming closer is not.
  hw::Obstacles near;
  near.add(0.3, 0, fp.distance({0.3, 0}));  // 3.5 cm from the footprint
  EXPECT_TRUE(hw::roll_out(fp, near, 0, 1.0, lim).admissible);
  EXPECT_FALSE(hw::roll_out(fp, near, 0.3, 0, lim).admissible);
}

TEST(DynamicWindow, EmptyScanDrivesStraightToTheGoal) {
  DynamicWindow dw(config());
  dw.set_goal(goal_at(4, 0));
  auto d = dw.step(scan_of({}), moving(0.5), 0);
  EXPECT_EQ(d.status, MotionStatus::moving);
  EXPECT_NEAR(d.cmd.v, 0.5 + 0.8 * 0.2, 1e-9);  // as fast as the window allows
  EXPECT_NEAR(d.cmd.w, 0, 1e-9);
  EXPECT_GT(d.admissible, 0);
}

TEST(DynamicWindow, WithoutAGoalItStandsStill) {
  DynamicWindow dw(config());
  auto d = dw.step(scan_of({}), moving(0.3), 0);
  EXPECT_EQ(d.status, MotionStatus::idle);
  EXPECT_EQ(d.cmd.v, 0);
  EXPECT_EQ(d.cmd.w, 0);
}

TEST(DynamicWindow, TurnsAwayFromAnObstacleAhead) {
  DynamicWindow dw(config());
  dw.set_goal(goal_at(5, 0));
  // A post 1.2 m ahead, slightly right of the line to the goal: pass it on the left.
  auto d = dw.step(scan_of({{1.2, -0.1, 0.25}}), moving(0.5), 0);
  EXPECT_EQ(d.status, MotionStatus::moving);
  EXPECT_GT(d.cmd.w, 0.1);
  EXPECT_LE(d.cmd.v, 0.5 + 0.8 * 0.2 + 1e-9);
}

TEST(DynamicWindow, StopsWhenSomethingIsInsideTheSafetyDistance) {
  DynamicWindow dw(config());
  dw.set_goal(goal_at(5, 0));
  // A disc whose surface is 3 cm from the footprint's edge, ahead and to the left.
  double at = 0.265 + 0.03 + 0.1;
  auto d = dw.step(scan_of({{at * std::cos(0.5), at * std::sin(0.5), 0.1}}), moving(0.4), 0);
  EXPECT_EQ(d.status, MotionStatus::blocked);
  EXPECT_EQ(d.cmd.v, 0);
  EXPECT_EQ(d.cmd.w, 0);
  EXPECT_NEAR(d.clearance, 0.03, 2e-3);
  EXPECT_GT(d.nearest.y(), 0);
  // Gone again: the robot goes on by itself.
  d = dw.step(scan_of({}), moving(0), 0.2);
  EXPECT_EQ(d.status, MotionStatus::moving);
  EXPECT_GT(d.cmd.v, 0) << d.admissible << " w " << d.cmd.w;
}

TEST(DynamicWindow, KeepsTheKeepDistance) {
  DynamicWindow dw(config());
  dw.set_goal(goal_at(1.5, 0, 1.0));  // person following: stay 1 m from the person at 1.5 m
  auto far = dw.step(scan_of({{1.5, 0, 0.2}}), moving(0.3), 0);
  EXPECT_EQ(far.status, MotionStatus::moving);
  EXPECT_NEAR(far.remaining, 0.5, 1e-9);
  // The speed lets the base stop within the 0.5 m left: v <= sqrt(a * d).
  EXPECT_LE(far.cmd.v, std::sqrt(0.8 * 0.5) + 1e-9);
  EXPECT_GT(far.cmd.v, 0);

  DynamicWindow near(config());
  near.set_goal(goal_at(1.05, 0, 1.0));  // already at the keep distance
  auto d = near.step(scan_of({{1.05, 0, 0.2}}), moving(0), 0);
  EXPECT_EQ(d.status, MotionStatus::reached);
  EXPECT_EQ(d.cmd.v, 0);
}

// Holding (v, w) for one control period and then braking as hard as the base can along the
// same arc: the least distance between the footprint and the discs on the way (an independent
// check of the planner's admissibility rule).
double braking_clearance(const Twist& cmd, const std::vector<Disc>& discs, double period = 0.2) {
  const double a = 0.8, alpha = 2.0, r = 0.265;
  double stop = std::max(cmd.v / a, std::abs(cmd.w) / alpha), worst = INFINITY;
  for (double t = 0; t <= period + stop + 1e-9; t += 0.005) {
    // Arc length (and turn) covered: full speed, then a linear fall to zero over `stop`.
    double b = std::min(std::max(t - period, 0.0), stop);
    double f = period + (stop > 0 ? b - b * b / (2 * stop) : 0);
    double s = cmd.v * std::min(t, period) + (t > period ? cmd.v * (f - period) : 0);
    double th = cmd.w * std::min(t, period) + (t > period ? cmd.w * (f - period) : 0);
    double x = std::abs(cmd.w) > 1e-9 ? s / th * std::sin(th) : s, y = std::abs(cmd.w) > 1e-9 ? s / th * (1 - std::cos(th)) : 0;
    for (const auto& d : discs) worst = std::min(worst, std::hypot(d.x - x, d.y - y) - d.r - r);
  }
  return worst;
}

TEST(DynamicWindow, AlwaysKeepsRoomToBrakeBeforeAWall) {
  // A wall across the way 0.92 m ahead, no gap near: whatever the robot does at speed, it must be
  // able to stop clear of it. Holding 0.9 m/s it would not (0.18 m of reaction, 0.51 m of braking).
  std::vector<Disc> wall;
  for (double y = -3; y <= 3; y += 0.05) wall.push_back({0.95, y, 0.03});
  ASSERT_LT(braking_clearance({0.9, 0}, wall), 0);
  for (double v : {0.3, 0.6, 0.9}) {
    DynamicWindow dw(config());
    dw.set_goal(goal_at(6, 0.5));
    auto d = dw.step(scan_of(wall), moving(v), 0);
    ASSERT_EQ(d.status, MotionStatus::moving) << v;
    EXPECT_LE(d.cmd.v, v) << "it does not speed up towards the wall";
    EXPECT_GT(braking_clearance(d.cmd, wall), 0.05) << "v " << d.cmd.v << " w " << d.cmd.w;
  }
}

// ---- the goal type's JSON form ----------------------------------------------------------------

TEST(GoalJson, BothKindsRoundTripAndBadFieldsAreNamed) {
  Goal rel;
  rel.heading = 0.25;
  rel.distance = 2;
  rel.keep_distance = 1;
  EXPECT_EQ(to_json(rel), json::parse(R"({"kind": "relative", "heading": 0.25, "distance": 2.0, "keep_distance": 1.0})"));
  Goal pt;
  pt.kind = Goal::Kind::point;
  pt.x = 7;
  pt.y = -2;
  pt.max_speed = 0.3;
  EXPECT_EQ(to_json(pt), json::parse(R"({"kind": "point", "x": 7.0, "y": -2.0, "max_speed": 0.3})"));
  for (const Goal& g : {rel, pt}) EXPECT_EQ(to_json(*hw::goal_from_json(to_json(g))), to_json(g));
  EXPECT_FALSE(hw::goal_from_json(json::object()).has_value());
  EXPECT_EQ(find_port_type("goal")->to_json(&pt)["kind"], "point");
  auto message = [](const char* text) {
    try {
      hw::goal_from_json(json::parse(text));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(R"({"kind": "point", "x": 1})").find("needs \"y\""), std::string::npos);
  EXPECT_NE(message(R"({"kind": "point", "x": 1, "y": 2, "heading": 0})").find("has no \"heading\""), std::string::npos);
  EXPECT_NE(message(R"({"kind": "circle"})").find("\"relative\" or \"point\""), std::string::npos);
  EXPECT_NE(message(R"({"kind": "relative", "heading": 0, "distance": -1})").find(">= 0"), std::string::npos);
  EXPECT_NE(message(R"({"kind": "point", "x": 1, "y": 2, "speed": 1})").find("unknown goal field \"speed\""),
            std::string::npos);
}

// ---- the node ---------------------------------------------------------------------------------

json node_params(json extra = json::object()) {
  if (!extra.contains("robot")) extra["robot"] = (source_dir() / "graphs" / "robots" / "b21.json").string();
  return extra;
}

BasePose at(double x, double y, double heading) {
  BasePose p;
  p.x = x, p.y = y, p.heading = heading;
  return p;
}

TEST(MotionControlNode, StandsStillWithoutAPoseOrAGoal) {
  NodeHarness h(motion_registry(), "motion.control", node_params());
  h.push("scan", scan_of({}));
  ASSERT_TRUE(h.step()) << h.error();
  ASSERT_NE(h.out<Twist>("cmd"), nullptr);  // no pose yet: zero, still fed to the base
  EXPECT_EQ(h.out<Twist>("cmd")->v, 0);
  h.push("odom", at(0, 0, 0));
  h.push("scan", scan_of({}));
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_EQ(h.out<Twist>("cmd")->v, 0);  // no goal
  EXPECT_EQ(h.out<Twist>("cmd")->w, 0);
  EXPECT_TRUE(h.all_events().empty());
}

TEST(MotionControlNode, RelativeGoalsCountFromTheirCapturePose) {
  NodeHarness h(motion_registry(), "motion.control", node_params());
  // Seen from (1, 0) facing +y (the capture pose of the camera frame that found it): 2 m ahead.
  auto meta = std::make_shared<WaveMeta>();
  meta->pose.x = 1, meta->pose.y = 0, meta->pose.heading = M_PI / 2;
  Goal g;
  g.distance = 2;
  h.push_packet("goal", Packet::make<Goal>(meta, g));
  h.push("odom", at(1, 1.95, 0));  // the robot has meanwhile arrived there
  h.push("scan", scan_of({}));
  ASSERT_TRUE(h.step()) << h.error();
  ASSERT_EQ(h.events().size(), 1u);
  EXPECT_EQ(h.events()[0].name, "goal.reached");
  EXPECT_NEAR(h.events()[0].payload["x"].get<double>(), 1, 1e-9);
  EXPECT_NEAR(h.events()[0].payload["y"].get<double>(), 2, 1e-9);
  // The same packet again is no new goal, and reached is reported once.
  h.push("scan", scan_of({}));
  ASSERT_TRUE(h.step());
  EXPECT_TRUE(h.events().empty());
  // Without a capture pose a goal counts from the pose the node has: 3 m to the left of (1, 1.95).
  Goal left;
  left.heading = M_PI / 2;
  left.distance = 3;
  h.push("goal", left);
  h.push("scan", scan_of({}));
  ASSERT_TRUE(h.step());
  EXPECT_TRUE(h.events().empty());
  EXPECT_GT(h.out<Twist>("cmd")->w, 0);  // turning left towards (1, 4.95)
}

TEST(MotionControlNode, ReportsBlockedOnceAndGoesOnWhenClear) {
  NodeHarness h(motion_registry(), "motion.control", node_params({{"goal", {{"kind", "point"}, {"x", 5}, {"y", 0}}}}));
  h.push("odom", at(0, 0, 0));
  // Someone steps in front: a leg 3 cm from the footprint's edge (laser 0.18 m ahead of the centre).
  double r = 0.265 + 0.03 + 0.075;
  Scan close = scan_of({{r - 0.18, 0, 0.075}});
  for (int i = 0; i < 3; ++i) {
    h.clock().advance(0.2);
    h.push("scan", close);
    ASSERT_TRUE(h.step()) << h.error();
    EXPECT_EQ(h.out<Twist>("cmd")->v, 0);
    EXPECT_EQ(h.out<Twist>("cmd")->w, 0);
  }
  ASSERT_EQ(h.all_events().size(), 1u);
  EXPECT_EQ(h.all_events()[0].name, "motion.blocked");
  EXPECT_NEAR(h.all_events()[0].payload["distance"].get<double>(), 0.03, 2e-3);
  h.clock().advance(0.2);
  h.push("scan", scan_of({}));
  ASSERT_TRUE(h.step());
  EXPECT_GT(h.out<Twist>("cmd")->v, 0);
  EXPECT_EQ(h.all_events().size(), 1u);
}

TEST(MotionControlNode, BadParametersAreConfigurationErrors) {
  auto message = [](json params) {
    try {
      NodeHarness h(motion_registry(), "motion.control", node_params(std::move(params)));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message({{"footprint", json::parse("[[1, 1], [2, 1], [2, 2]]")}}).find("footprint: "), std::string::npos);
  EXPECT_NE(message({{"goal", {{"kind", "point"}, {"x", 1}}}}).find("goal: "), std::string::npos);
  EXPECT_NE(message({{"clearance", 0.02}, {"safety_distance", 0.05}}).find("at least safety_distance"),
            std::string::npos);
  EXPECT_NE(message({{"robot", "/no/such/robot.json"}}).find("robot: "), std::string::npos);
  // At run time a bad footprint is refused and the node keeps the one it had.
  NodeHarness h(motion_registry(), "motion.control", node_params({{"goal", {{"kind", "point"}, {"x", 5}, {"y", 0}}}}));
  EXPECT_THROW(h.set_param("footprint", "huge"), ConfigError);
  h.push("odom", at(0, 0, 0));
  h.push("scan", scan_of({}));
  ASSERT_TRUE(h.step());
  EXPECT_GT(h.out<Twist>("cmd")->v, 0);
}

}  // namespace
}  // namespace fovea::testing
