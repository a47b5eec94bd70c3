#pragma once
// Shared set-up of the vision-skill scenario tests (issue 6, done-when 2): a simulated world, the
// base behaviour graphs/behaviours/robot.json on the virtual clock, the skill server with the
// vision skills declared, and what the tests look at — the skill events, the knowledge-base
// events of the object database (kb.*) and the packets of test.collect probes.
//
// A test scripts its skill switches in `run`'s boundary callback (between two waves, where the
// skill server may transact) and stops the run when its condition holds. Each file under
// tests/skills/vision_*_test.cpp is one skill's scenario.
#include <filesystem>
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hw/register.hpp"
#include "hw/sim/scenario.hpp"
#include "hw/sim/world_registry.hpp"
#include "operators/register.hpp"
#include "skills/skill_server.hpp"
#include "tests/support/test_nodes.hpp"

namespace fovea::testing {

namespace fs = std::filesystem;

inline fs::path source() { return FOVEA_SOURCE_DIR; }

inline const Registry& vision_registry() {
  static const Registry r = [] {
    Registry reg;
    register_builtin_operators(reg);
    register_hw_nodes(reg);
    register_test_nodes(reg);  // test.collect, for the probes
    return reg;
  }();
  return r;
}

// The bindings of skills/vision/*.json (the sequencer reads those; this layer takes them as code).
// track and follow take the object's class besides its identifier: the glue looks it up in the
// database (by_id below) so that their pipeline segments one colour, not thirteen; fullsearch
// takes the colours of its object list (list_args below).
// `behaviours` is where the behaviour files are: a test may point a skill at a probe file of
// tests/skills/data/ that includes the real behaviour and adds test.collect sinks.
inline std::vector<skills::SkillBinding> vision_skills() {
  using Then = skills::EventRule::Then;
  const fs::path b = source() / "graphs" / "behaviours" / "vision";
  return {
      {"search-object", b / "search.json", {"type", "color"},
       {{"search.found", "search.finished", Then::succeed}, {"sweep.finished", "search.failed", Then::fail}}},
      {"fullsearch", b / "fullsearch.json", {"objectlist", "colors", "pan", "tilt"}, {{"sweep.finished", "search.finished", Then::succeed}}},
      {"track", b / "track.json", {"objectid", "type", "color"}, {{"object.lost", "object.lost", Then::fail}}},
      {"follow-object", b / "follow.json", {"objectid", "type", "color"},
       {{"object.reached", "object.reached", Then::succeed}, {"object.lost", "object.lost", Then::fail}}},
      {"reset", b / "reset.json", {}, {{"database.empty", "reset.done", Then::succeed}}},
  };
}

// A lit room 8 × 6 m with the robot at (1, 3) looking along +x and the PTU at tilt -0.35;
// %OBJECTS% and %EVENTS% are filled in by room_scenario.
inline constexpr const char* kRoom = R"({"fovea_scenario": 1, "name": "skills", "seed": 3, "duration": 60,
  "robot": {"description": "../robots/b21.json", "start": {"x": 1, "y": 3, "heading": 0},
            "ptu": {"pan": 0, "tilt": -0.35}},
  "camera": {"rate": 5, "exposure": 0.02, "noise": 2},
  "world": {"ambient": 0.45, "floor": "lightgrey", "ceiling": "white", "ceiling_height": 2.6,
    "rooms": [{"name": "room", "min": [0, 0], "max": [8, 6]}],
    "lights": [{"name": "l1", "type": "lamp", "pos": [3, 3, 2.5], "intensity": 0.9, "range": 4}],
    "objects": [%OBJECTS%]}%EVENTS%})";

// `objects`: scenario objects (JSON, comma-separated); `events`: `, "events": [...]` or empty.
inline sim::Scenario room_scenario(const std::string& objects, const std::string& events = "") {
  std::string text = kRoom;
  text.replace(text.find("%OBJECTS%"), 9, objects);
  text.replace(text.find("%EVENTS%"), 8, events);
  auto r = sim::load_scenario_text(text, "skills.json", source() / "graphs" / "scenarios");
  for (const auto& e : r.errors) ADD_FAILURE() << format(e);
  return std::move(r.scenario);
}

class VisionScenario : public ::testing::Test {
 protected:
  void start(sim::Scenario scenario, std::vector<skills::SkillBinding> bindings = vision_skills()) {
    Collector::get().reset();
    world_ = std::make_shared<sim::World>(std::move(scenario));
    sim::register_world("sim", world_);
    const fs::path base = source() / "graphs" / "behaviours" / "robot.json";
    LoadResult g = load_graph_file(base);
    if (g.ok()) g.errors = validate_graph(g.graph, vision_registry());
    for (const auto& e : g.errors) ADD_FAILURE() << format(e);
    rt_ = std::make_unique<Runtime>(vision_registry(), std::move(g.graph), RunOptions{.deterministic = true});
    server_ = std::make_unique<skills::SkillServer>(*rt_, base);
    for (auto& b : bindings) server_->declare(std::move(b));
    rt_->bus().subscribe({"kb.*"}, {}, [this](const Event& e) { kb_.push_back(e); });
  }
  void TearDown() override {
    server_.reset();
    rt_.reset();
    sim::unregister_world("sim");
  }

  // Runs until `until` (simulated seconds) or until `done` says so; `at_boundary` runs between
  // waves with the number of waves so far (activations happen there), then the skill server
  // settles (ended skills leave the graph).
  void run(double until, const std::function<void(int64_t)>& at_boundary, const std::function<bool()>& done) {
    rt_->on_boundary([&](int64_t waves) {
      at_boundary(waves);
      for (auto& e : server_->take_events()) events_.push_back(e);
      auto s = server_->settle();
      EXPECT_TRUE(s.ok) << s.message;
      if (done()) rt_->stop();
    });
    rt_->on_wave([&](const WaveMeta& m) {
      now_ = m.stamp;
      if (m.stamp >= until) rt_->stop();
    });
    rt_->run();
  }

  uint64_t activate(const std::string& skill, const json& args) {
    auto r = server_->activate(skill, args);
    EXPECT_TRUE(r.ok) << skill << ": " << r.message;
    return r.activation;
  }

  // The first skill event of that name (of the activation, when given), or nullptr.
  const skills::SkillEvent* event(const std::string& name, uint64_t activation = 0) const {
    for (const auto& e : events_)
      if (e.name == name && (activation == 0 || e.activation == activation)) return &e;
    return nullptr;
  }

  // The kb.assert of an identifier, or nullptr.
  const Event* asserted(const std::string& id) const {
    for (const auto& e : kb_)
      if (e.name == "kb.assert" && e.payload["id"] == id) return &e;
    return nullptr;
  }

  // Arguments of track and follow for an identifier: the class its kb.assert gave it.
  json by_id(const std::string& id) const {
    const Event* a = asserted(id);
    if (!a) return {{"objectid", id}};
    return {{"objectid", id}, {"type", a->payload["type"]}, {"color", a->payload["color"]}};
  }

  // Arguments of fullsearch for an object list: the list and its colours.
  static json list_args(const json& list) {
    json colors = json::array();
    for (const auto& o : list)
      if (std::find(colors.begin(), colors.end(), o["color"]) == colors.end()) colors.push_back(o["color"]);
    return {{"objectlist", list}, {"colors", colors}};
  }

  // Identifiers asserted and not retracted so far: what the database holds.
  std::vector<std::string> live_ids() const {
    std::vector<std::string> ids;
    for (const auto& e : kb_) {
      const std::string id = e.payload.value("id", "");
      if (e.name == "kb.assert") ids.push_back(id);
      if (e.name == "kb.retract") std::erase(ids, id);
    }
    return ids;
  }

  bool holds(const std::string& id) const {
    const auto ids = live_ids();
    return std::find(ids.begin(), ids.end(), id) != ids.end();
  }

  // Distance on the floor from an entry's pos3d (odometry frame = world frame here: the base
  // starts without odometry error) to the scenario object `name` at time t.
  double distance_to(const json& pos3d, const std::string& name, double t) const {
    const auto& objs = world_->scenario().objects;
    for (size_t i = 0; i < objs.size(); ++i) {
      if (objs[i].name != name) continue;
      auto at = world_->object_at(i, t);
      if (!at) return 1e9;
      return std::hypot(pos3d[0].get<double>() - at->x(), pos3d[1].get<double>() - at->y());
    }
    ADD_FAILURE() << "no scenario object " << name;
    return 1e9;
  }

  std::shared_ptr<sim::World> world_;
  std::unique_ptr<Runtime> rt_;
  std::unique_ptr<skills::SkillServer> server_;
  std::vector<skills::SkillEvent> events_;
  std::vector<Event> kb_;
  double now_ = 0;
};

}  // namespace fovea::testing
