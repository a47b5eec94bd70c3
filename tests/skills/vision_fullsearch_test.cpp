// fullsearch as a behaviour switch in the simulator (issue 6, done-when 2): in the office scenario
// with the base standing still, the PTU sweeps its grid and the skill reports every object of the
// list in view from there — each with an identifier the database still holds, of the right class,
// where the object is.
#include "tests/skills/vision_scenario.hpp"

namespace fovea::testing {
namespace {

using VisionFullsearch = VisionScenario;

// The office scenario (graphs/scenarios/office.json) without its scripted drive and gaze: the
// robot stands at its start pose (1.2, 1.2, heading 0.3) and only the skill moves the PTU; 5 Hz
// is enough for the 0.5 s dwell.
sim::Scenario office_standing() {
  auto r = sim::load_scenario(source() / "graphs" / "scenarios" / "office.json");
  for (const auto& e : r.errors) ADD_FAILURE() << format(e);
  r.scenario.drive.clear();
  r.scenario.gaze.clear();
  r.scenario.camera.rate = 5;
  return std::move(r.scenario);
}

TEST_F(VisionFullsearch, FindsEveryObjectOfTheListInTheOffice) {
  start(office_standing());
  // What the office shows from the start pose, by scenario object name.
  const std::vector<std::pair<json, std::string>> wanted = {
      {{{"type", "ball"}, {"color", "red"}}, "red_ball"},
      {{{"type", "ball"}, {"color", "blue"}}, "blue_ball"},
      {{{"type", "cylinder"}, {"color", "yellow"}}, "yellow_cylinder"},
      {{{"type", "block"}, {"color", "green"}}, "green_block"},
  };
  json list = json::array();
  for (const auto& [o, _] : wanted) list.push_back(o);
  // The half of the default grid that faces the room (the other pans look at the walls 1.2 m
  // away): 4 × 2 positions keep the test short under ASan.
  json args = list_args(list);
  args["pan"] = {-0.6, 0.0, 0.6, 1.2};
  uint64_t search = 0;
  run(30, [&](int64_t waves) { if (waves == 1) search = activate("fullsearch", args); },
      [&] { return event("search.finished") != nullptr; });
  const skills::SkillEvent* done = event("search.finished", search);
  ASSERT_TRUE(done) << "the sweep did not finish";
  EXPECT_EQ(done->end, skills::SkillEvent::End::succeeded);
  EXPECT_EQ(done->payload["positions"], 8);
  const auto robot = world_->robot_at(done->stamp);
  EXPECT_NEAR(robot.pose.x, 1.2, 1e-6) << "the base stood still";
  EXPECT_NEAR(robot.pose.y, 1.2, 1e-6);

  for (const auto& [o, name] : wanted) {
    bool found = false;
    for (const auto& id : done->payload["ids"]) {
      const Event* a = asserted(id);
      ASSERT_TRUE(a) << id;
      if (a->payload["type"] == o["type"] && a->payload["color"] == o["color"])
        found = found || distance_to(a->payload["pos3d"], name, done->stamp) < 0.6;
    }
    EXPECT_TRUE(found) << name << " is not among " << done->payload["ids"].dump();
  }
  for (const auto& id : done->payload["ids"]) {
    EXPECT_TRUE(holds(id)) << id << " was reported but is no longer in the database";
    const Event* a = asserted(id);
    bool listed = false;
    for (const auto& o : list) listed = listed || (a->payload["type"] == o["type"] && a->payload["color"] == o["color"]);
    EXPECT_TRUE(listed) << id << " is a " << a->payload["color"] << " " << a->payload["type"] << ", not in the list";
  }
  EXPECT_TRUE(server_->active().empty());
  EXPECT_FALSE(rt_->graph().nodes.contains("sweep"));
}

}  // namespace
}  // namespace fovea::testing
