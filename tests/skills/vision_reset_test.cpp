// reset as a behaviour switch in the simulator (issue 6, done-when 2): a search fills the object
// database (the base behaviour's, so the entries outlive the search); reset retracts every entry
// (kb.retract, reason reset), then kb.reset, and ends with reset.done on the empty database.
#include "tests/skills/vision_scenario.hpp"

namespace fovea::testing {
namespace {

using VisionReset = VisionScenario;

TEST_F(VisionReset, EmptiesTheDatabase) {
  start(room_scenario(R"({"name": "red", "type": "ball", "color": "red", "pos": [3.0, 3.5], "diameter": 0.22},
                         {"name": "blue", "type": "ball", "color": "blue", "pos": [3.2, 2.4], "diameter": 0.22},
                         {"name": "yellow", "type": "cylinder", "color": "yellow", "pos": [4.5, 3.0], "diameter": 0.3, "height": 0.6})"));
  uint64_t reset = 0;
  std::vector<std::string> before;
  run(10,
      [&](int64_t waves) {
        if (waves == 1) activate("search-object", json::array({"notype", "nocolor"}));
        if (reset == 0 && event("search.finished")) {
          before = live_ids();
          reset = activate("reset", json::array());
        }
      },
      [&] { return reset != 0 && event("reset.done", reset); });
  ASSERT_FALSE(before.empty()) << "the search identified nothing";
  EXPECT_GE(before.size(), 3u) << "the three objects in view";
  const skills::SkillEvent* done = event("reset.done", reset);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->end, skills::SkillEvent::End::succeeded);
  EXPECT_EQ(done->payload["ids"], json::array()) << "the entries after the reset";
  // A kb.retract (reason reset) for every entry the search left, then one kb.reset.
  std::vector<std::string> retracted;
  int resets = 0;
  for (const auto& e : kb_) {
    if (e.name == "kb.retract" && e.payload["reason"] == "reset") retracted.push_back(e.payload["id"]);
    if (e.name == "kb.reset") {
      ++resets;
      EXPECT_EQ(e.payload["retracted"], before.size());
    }
  }
  std::ranges::sort(before);
  std::ranges::sort(retracted);
  EXPECT_EQ(retracted, before);
  EXPECT_GE(resets, 1);
  EXPECT_TRUE(live_ids().empty());
  EXPECT_TRUE(server_->active().empty());
  EXPECT_TRUE(rt_->graph().nodes.contains("db"));
}

}  // namespace
}  // namespace fovea::testing
