// The vision server's five skills as behaviour switches in the simulator (issue 6, done-when 2):
// each test runs graphs/behaviours/robot.json on the virtual clock, activates a skill through the
// skill server between two waves, and checks the skill's events and the object database.
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "hw/register.hpp"
#include "hw/sim/scenario.hpp"
#include "hw/sim/world_registry.hpp"
#include "operators/register.hpp"
#include "skills/skill_server.hpp"

namespace fovea::testing {
namespace {

namespace fs = std::filesystem;
using skills::EventRule;
using skills::SkillBinding;
using skills::SkillEvent;
using Then = EventRule::Then;

fs::path source() { return FOVEA_SOURCE_DIR; }

const Registry& registry() {
  static const Registry r = [] {
    Registry reg;
    register_builtin_operators(reg);
    register_hw_nodes(reg);
    return reg;
  }();
  return r;
}

// The bindings of skills/vision/*.json (the sequencer reads those; this layer takes them as code).
std::vector<SkillBinding> vision_skills() {
  const fs::path b = source() / "graphs" / "behaviours" / "vision";
  return {
      {"search-object", b / "search.json", {"type", "color"},
       {{"search.found", "search.finished", Then::succeed}, {"sweep.finished", "search.failed", Then::fail}}},
      {"fullsearch", b / "fullsearch.json", {"objectlist"}, {{"sweep.finished", "search.finished", Then::succeed}}},
      {"track", b / "track.json", {"objectid"}, {{"object.lost", "object.lost", Then::fail}}},
      {"follow-object", b / "follow.json", {"objectid"},
       {{"object.reached", "object.reached", Then::succeed}, {"object.lost", "object.lost", Then::fail}}},
      {"reset", b / "reset.json", {}, {{"kb.reset", "reset.done", Then::succeed}}},
  };
}

// A lit room with the robot at (1, 3) looking along +x, and coloured objects around it.
constexpr const char* kRoom = R"({"fovea_scenario": 1, "name": "skills", "seed": 3, "duration": 60,
  "robot": {"description": "../robots/b21.json", "start": {"x": 1, "y": 3, "heading": 0},
            "ptu": {"pan": 0, "tilt": -0.35}},
  "camera": {"rate": 10, "exposure": 0.02, "noise": 2},
  "world": {"ambient": 0.45, "floor": "lightgrey", "ceiling": "white", "ceiling_height": 2.6,
    "rooms": [{"name": "room", "min": [0, 0], "max": [8, 6]}],
    "lights": [{"name": "l1", "type": "lamp", "pos": [3, 3, 2.5], "intensity": 0.9, "range": 4}],
    "objects": [%OBJECTS%]}%EVENTS%})";

class VisionSkills : public ::testing::Test {
 protected:
  void start(const std::string& objects, const std::string& events = "") {
    std::string text = kRoom;
    text.replace(text.find("%OBJECTS%"), 9, objects);
    text.replace(text.find("%EVENTS%"), 8, events);
    auto r = sim::load_scenario_text(text, "skills.json", source() / "graphs" / "scenarios");
    for (const auto& e : r.errors) ADD_FAILURE() << format(e);
    world_ = std::make_shared<sim::World>(std::move(r.scenario));
    sim::register_world("sim", world_);
    const fs::path base = source() / "graphs" / "behaviours" / "robot.json";
    LoadResult g = load_graph_file(base);
    if (g.ok()) g.errors = validate_graph(g.graph, registry());
    for (const auto& e : g.errors) ADD_FAILURE() << format(e);
    rt_ = std::make_unique<Runtime>(registry(), std::move(g.graph), RunOptions{.deterministic = true});
    server_ = std::make_unique<skills::SkillServer>(*rt_, base);
    for (auto& b : vision_skills()) server_->declare(b);
    rt_->bus().subscribe({"kb.*"}, {}, [this](const Event& e) { kb_.push_back(e); });
  }
  void TearDown() override {
    server_.reset();
    rt_.reset();
    sim::unregister_world("sim");
  }

  // Runs until `until` (simulated seconds) or until `done` says so; `at_boundary` runs between
  // waves with the number of waves so far (activations happen there).
  void run(double until, const std::function<void(int64_t)>& at_boundary, const std::function<bool()>& done) {
    rt_->on_boundary([&](int64_t waves) {
      at_boundary(waves);
      for (auto& e : server_->take_events()) events_.push_back(e);
      auto s = server_->settle();
      EXPECT_TRUE(s.ok) << s.message;
      if (done()) rt_->stop();
    });
    rt_->on_wave([&](const WaveMeta& m) {
      if (m.stamp >= until) rt_->stop();
    });
    rt_->run();
  }

  const SkillEvent* event(const std::string& name) const {
    for (const auto& e : events_)
      if (e.name == name) return &e;
    return nullptr;
  }

  std::shared_ptr<sim::World> world_;
  std::unique_ptr<Runtime> rt_;
  std::unique_ptr<skills::SkillServer> server_;
  std::vector<SkillEvent> events_;
  std::vector<Event> kb_;
};

TEST_F(VisionSkills, SearchStopsAtTheFirstRedBall) {
  start(R"({"name": "blue", "type": "ball", "color": "blue", "pos": [3.2, 3.0], "diameter": 0.25},
           {"name": "red", "type": "ball", "color": "red", "pos": [2.8, 4.2], "diameter": 0.25})");
  run(30, [&](int64_t waves) {
        if (waves == 1) {
          auto r = server_->activate("search-object", json::array({"ball", "red"}));
          ASSERT_TRUE(r.ok) << r.message;
        }
      },
      [&] { return event("search.finished") || event("search.failed"); });
  const SkillEvent* found = event("search.finished");
  ASSERT_TRUE(found) << "no search.finished; events: " << events_.size();
  EXPECT_EQ(found->end, SkillEvent::End::succeeded);
  ASSERT_EQ(found->payload["ids"].size(), 1u);
  bool red = false;
  for (const auto& e : kb_) {
    if (e.name == "kb.assert" && e.payload["id"] == found->payload["ids"][0])
      red = e.payload["type"] == "ball" && e.payload["color"] == "red";
  }
  EXPECT_TRUE(red) << "the id found is the red ball's";
  EXPECT_TRUE(server_->active().empty());
  EXPECT_FALSE(rt_->graph().nodes.contains("classify"));  // the search left the graph
}

}  // namespace
}  // namespace fovea::testing
