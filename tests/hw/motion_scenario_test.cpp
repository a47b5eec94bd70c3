// Motion control in closed loop with the simulated world on the virtual clock: every laser period
// the world's scan and odometry go to the planner and its twist to the simulated base. Round a
// post to the goal without touching it; `no_path` when a wall shuts the way; a door the B21
// passes, and the same door refused once the footprint grows (the robot carrying a palette).
#include <cmath>

#include <gtest/gtest.h>

#include "hw/motion/dynamic_window.hpp"
#include "hw/motion/motion_control_node.hpp"
#include "hw/sim/scenario.hpp"
#include "tests/hw/hw_test_support.hpp"
#include "tests/hw/motion_test_support.hpp"
#include "tests/support/harness.hpp"

namespace fovea::testing {
namespace {

using hw::MotionStatus;

sim::Scenario load(const char* name) {
  auto r = sim::load_scenario(source_dir() / "tests" / "data" / "scenarios" / name);
  for (const auto& e : r.errors) ADD_FAILURE() << format(e);
  return r.scenario;
}

hw::PlannerConfig config_for(const sim::Scenario& s) {
  hw::PlannerConfig c;
  c.limits = s.robot.base;
  c.laser_x = s.robot.laser.mount.xyz.x();
  c.laser_y = s.robot.laser.mount.xyz.y();
  c.laser_yaw = s.robot.laser.mount.rpy.z();
  c.footprint = hw::Footprint::circle(s.robot.footprint_radius);
  c.period = 1.0 / s.robot.laser.rate;
  return c;
}

struct PlannerRun {
  LoopResult loop;
  MotionStatus status = MotionStatus::idle;
  std::string reason;
  int reached = 0, no_path = 0, blocked = 0;  // transitions into each status
};

// The planner alone, driving the scenario's robot to `goal` (odometry = world frame here).
PlannerRun run_planner(const char* scenario, Eigen::Vector2d goal, double seconds) {
  sim::World world(load(scenario));
  hw::DynamicWindow dw(config_for(world.scenario()));
  hw::MotionGoal g;
  g.point = goal;
  dw.set_goal(g);
  PlannerRun run;
  MotionStatus last = MotionStatus::idle;
  run.loop = drive(
      world, seconds,
      [&](const Scan& scan, const BasePose& odom, double t) {
        auto d = dw.step(scan, odom, t);
        if (d.status != last) {
          run.reached += d.status == MotionStatus::reached;
          run.no_path += d.status == MotionStatus::no_path;
          run.blocked += d.status == MotionStatus::blocked;
        }
        last = run.status = d.status;
        run.reason = d.reason;
        return d.cmd;
      },
      [&] { return run.status == MotionStatus::reached || run.status == MotionStatus::no_path; });
  return run;
}

TEST(MotionScenario, ReachesAGoalRoundAPostWithoutTouchingIt) {
  PlannerRun run = run_planner("motion_obstacle.json", {7, 2}, 30);
  ASSERT_EQ(run.status, MotionStatus::reached) << run.reason << " after " << run.loop.end_time << " s";
  EXPECT_EQ(run.reached, 1);
  EXPECT_EQ(run.blocked, 0);
  EXPECT_TRUE(run.loop.collisions.empty()) << run.loop.collisions.front().name;
  const BasePose& end = run.loop.path.back();
  EXPECT_LT(std::hypot(end.x - 7, end.y - 2), 0.1 + 0.05);  // the tolerance, plus braking after the last scan
  // It went round the post (centre (4, 2.15), radius 0.4): beside it, at least 0.4 + 0.265 off.
  double off = 0;
  for (const auto& p : run.loop.path)
    if (std::abs(p.x - 4) < 0.1) off = std::max(off, std::abs(p.y - 2.15));
  EXPECT_GT(off, 0.665);
  RecordProperty("seconds_to_goal", std::to_string(run.loop.end_time));
}

TEST(MotionScenario, ReportsNoPathWhenAWallShutsTheWay) {
  PlannerRun run = run_planner("motion_shut.json", {7, 2}, 30);
  ASSERT_EQ(run.status, MotionStatus::no_path) << "after " << run.loop.end_time << " s";
  EXPECT_EQ(run.no_path, 1);
  EXPECT_EQ(run.reason, "no way in the map");
  EXPECT_TRUE(run.loop.collisions.empty());
  for (const auto& p : run.loop.path) EXPECT_LT(p.x, 4);
  RecordProperty("seconds_to_no_path", std::to_string(run.loop.end_time));
}


// The node itself through the harness: scans and odometry pushed each laser period on the
// harness clock, the goal as a parameter, the footprint changed while it runs.
struct NodeRun {
  LoopResult loop;
  std::vector<Event> events;
};

// `change(h, t)` runs before each step (set a parameter at some time); the run ends at the
// first goal.reached or motion.no_path.
NodeRun run_node(sim::World& world, json params, double seconds,
                 const std::function<void(NodeHarness&, double)>& change = [](NodeHarness&, double) {}) {
  params["robot"] = (source_dir() / "graphs" / "robots" / "b21.json").string();
  NodeHarness h(motion_registry(), "motion.control", params);
  NodeRun run;
  bool done = false;
  run.loop = drive(
      world, seconds,
      [&](const Scan& scan, const BasePose& odom, double t) {
        h.clock().set(t);
        change(h, t);
        h.push("scan", scan);
        h.push("odom", odom);
        EXPECT_TRUE(h.step()) << h.error();
        for (const auto& e : h.events()) {
          run.events.push_back(e);
          done = done || e.name == "goal.reached" || e.name == "motion.no_path";
        }
        const Twist* cmd = h.out<Twist>("cmd");
        EXPECT_NE(cmd, nullptr);
        return cmd ? *cmd : Twist{};
      },
      [&] { return done; });
  return run;
}


const json kThroughTheDoor = {{"kind", "point"}, {"x", 8.0}, {"y", 2.0}};

TEST(MotionScenario, TheB21PassesTheDoor) {
  sim::World world(load("motion_door.json"));
  NodeRun run = run_node(world, {{"goal", kThroughTheDoor}}, 40);
  ASSERT_EQ(count_events(run.events, "goal.reached"), 1) << "after " << run.loop.end_time << " s";
  EXPECT_EQ(count_events(run.events, "motion.no_path"), 0);
  EXPECT_EQ(count_events(run.events, "motion.blocked"), 0);
  EXPECT_TRUE(run.loop.collisions.empty());
  const Event& reached = run.events.back();
  EXPECT_NEAR(reached.payload["x"].get<double>(), 8, 1e-9);
  EXPECT_LE(reached.payload["distance"].get<double>(), 0.1);
  EXPECT_GT(run.loop.path.back().x, 7.8);
  RecordProperty("seconds_to_goal", std::to_string(run.loop.end_time));
}

TEST(MotionScenario, CarryingAPaletteTheSameDoorHasNoPath) {
  sim::World world(load("motion_door.json"));
  // After a second on its way the robot picks up a palette 1.2 m wide: the door is 0.9 m.
  const json palette = json::parse("[[0.45, 0.6], [-0.3, 0.6], [-0.3, -0.6], [0.45, -0.6]]");
  NodeRun run = run_node(world, {{"goal", kThroughTheDoor}}, 40, [&](NodeHarness& h, double t) {
    if (std::abs(t - 1.0) < 1e-9) h.set_param("footprint", palette);
  });
  ASSERT_EQ(count_events(run.events, "motion.no_path"), 1) << "after " << run.loop.end_time << " s";
  EXPECT_EQ(count_events(run.events, "goal.reached"), 0);
  EXPECT_EQ(run.events.back().payload["reason"], "no way in the map");
  EXPECT_TRUE(run.loop.collisions.empty());
  for (const auto& p : run.loop.path) EXPECT_LT(p.x, 5 - 0.3);
  RecordProperty("seconds_to_no_path", std::to_string(run.loop.end_time));
}


TEST(MotionScenario, FollowsAPersonAtTheKeepDistance) {
  sim::World world(load("motion_follow.json"));
  NodeHarness h(motion_registry(), "motion.control",
                {{"robot", (source_dir() / "graphs" / "robots" / "b21.json").string()}, {"keep_distance", 1.0}});
  double nearest = INFINITY;
  std::vector<Event> events;
  LoopResult loop = drive(world, 16, [&](const Scan& scan, const BasePose& odom, double t) {
    h.clock().set(t);
    // What a person tracker would report each frame: direction and distance from the robot.
    auto person = world.person_at(0, t);
    EXPECT_TRUE(person.has_value());
    double dx = person->pos.x() - odom.x, dy = person->pos.y() - odom.y;
    Goal g;
    g.heading = std::remainder(std::atan2(dy, dx) - odom.heading, 2 * M_PI);
    g.distance = std::hypot(dx, dy);
    nearest = std::min(nearest, g.distance);
    h.push("goal", g);
    h.push("scan", scan);
    h.push("odom", odom);
    EXPECT_TRUE(h.step()) << h.error();
    for (const auto& e : h.events()) events.push_back(e);
    return *h.out<Twist>("cmd");
  });
  EXPECT_TRUE(loop.collisions.empty());
  EXPECT_GT(nearest, 0.85);  // never much nearer than the keep distance
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().name, "goal.reached");
  EXPECT_EQ(count_events(events, "motion.no_path"), 0);
  // Anna stopped at (8, 1.5) at t = 11 s; the robot stands 1 m short of her.
  const BasePose& end = loop.path.back();
  EXPECT_NEAR(std::hypot(8 - end.x, 1.5 - end.y), 1.0, 0.15);
  EXPECT_LT(std::abs(end.v), 0.01);
  // While she walked (0.5 m/s), it kept up: 2 s before she stopped it was within 0.5 m of the keep distance.
  const BasePose& mid = loop.path[static_cast<size_t>(9.0 * world.robot().laser.rate)];
  EXPECT_NEAR(std::hypot(2.5 + 0.5 * 9.0 - mid.x, 1.5 - mid.y), 1.0, 0.5);
}

}  // namespace
}  // namespace fovea::testing
