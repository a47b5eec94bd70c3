// search-object as a behaviour switch in the simulator (issue 6, done-when 2): the PTU sweeps
// until the first red ball is identified; the skill ends with its id and leaves the graph, and
// the object database (the base behaviour's) keeps the entry.
#include "tests/skills/vision_scenario.hpp"

namespace fovea::testing {
namespace {

using VisionSearch = VisionScenario;

TEST_F(VisionSearch, StopsAtTheFirstRedBall) {
  start(room_scenario(R"({"name": "blue", "type": "ball", "color": "blue", "pos": [3.2, 3.0], "diameter": 0.25},
                         {"name": "red", "type": "ball", "color": "red", "pos": [2.8, 4.2], "diameter": 0.25})"));
  run(30, [&](int64_t waves) { if (waves == 1) activate("search-object", json::array({"ball", "red"})); },
      [&] { return event("search.finished") || event("search.failed"); });
  const skills::SkillEvent* found = event("search.finished");
  ASSERT_TRUE(found) << "no search.finished; events: " << events_.size();
  EXPECT_EQ(found->end, skills::SkillEvent::End::succeeded);
  ASSERT_EQ(found->payload["ids"].size(), 1u);
  const std::string id = found->payload["ids"][0];
  const Event* a = asserted(id);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->payload["type"], "ball");
  EXPECT_EQ(a->payload["color"], "red");
  EXPECT_LT(distance_to(a->payload["pos3d"], "red", found->stamp), 0.3);
  EXPECT_TRUE(server_->active().empty());
  EXPECT_FALSE(rt_->graph().nodes.contains("classify"));  // the search left the graph
  EXPECT_TRUE(rt_->graph().nodes.contains("db"));         // the database did not
  EXPECT_TRUE(holds(id));
}

}  // namespace
}  // namespace fovea::testing
