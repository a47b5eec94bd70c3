// follow-object as a behaviour switch in the simulator (issue 6, done-when 2): search-object
// identifies a red ball ahead, then follow drives the base to it through motion.control while
// the PTU holds it in view; the skill ends with object.reached and leaves the graph.
#include "tests/skills/vision_scenario.hpp"

namespace fovea::testing {
namespace {

using VisionFollow = VisionScenario;

TEST_F(VisionFollow, DrivesToTheBallAndEndsWithObjectReached) {
  start(room_scenario(R"({"name": "red", "type": "ball", "color": "red", "pos": [3.6, 3.4], "diameter": 0.22})"));
  std::string id;
  uint64_t follow = 0;
  run(20,
      [&](int64_t waves) {
        if (waves == 1) activate("search-object", json::array({"ball", "red"}));
        if (follow == 0 && event("search.finished")) {
          id = event("search.finished")->payload["ids"][0];
          follow = activate("follow-object", by_id(id));
        }
      },
      [&] { return follow != 0 && (event("object.reached", follow) || event("object.lost", follow)); });
  ASSERT_FALSE(id.empty()) << "search found no red ball";
  const skills::SkillEvent* reached = event("object.reached", follow);
  ASSERT_TRUE(reached) << (event("object.lost", follow) ? "lost the ball" : "never reached it");
  EXPECT_EQ(reached->end, skills::SkillEvent::End::succeeded);
  EXPECT_EQ(reached->payload["id"], id);
  EXPECT_LE(reached->payload["distance"].get<double>(), 0.9);
  // The base drove there (it started 2.6 m from the ball) and the skill left the graph.
  const auto robot = world_->robot_at(now_);
  const double left = std::hypot(3.6 - robot.pose.x, 3.4 - robot.pose.y);
  EXPECT_LT(left, 1.2) << "robot at " << robot.pose.x << ", " << robot.pose.y;
  EXPECT_GT(left, 0.5) << "it stops short of the ball";
  EXPECT_TRUE(server_->active().empty());
  EXPECT_FALSE(rt_->graph().nodes.contains("motion"));
  EXPECT_TRUE(holds(id));  // the database keeps the ball for move-to-object-blind
}

}  // namespace
}  // namespace fovea::testing
