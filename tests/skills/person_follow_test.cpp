// startup-person then follow-person in the simulator (issue 7, done-when 3): the skill server applies
// graphs/behaviours/person/{startup,follow}.json on top of graphs/behaviours/robot.json on the
// virtual clock; the bindings come from the declarations in skills/person/*.json (their `from`
// rules), so the test checks those too. Scenario: tests/data/scenarios/person_follow.json.
#include <cmath>
#include <filesystem>
#include <fstream>

#include "hw/sim/world_registry.hpp"
#include "skills/skill_server.hpp"
#include "tests/hw/hw_test_support.hpp"  // hw_registry, source_dir

namespace fovea::testing {
namespace {

namespace fs = std::filesystem;
using Then = skills::EventRule::Then;
using skills::SkillEvent;
const auto& source = source_dir;
const auto& registry = hw_registry;

// The skill glue's reading of a declaration: its behaviour, its arguments (plus `extra`
// placeholders the test sets), and each event from its `from` node event.
skills::SkillBinding binding(const std::string& file, const std::vector<std::string>& extra) {
  std::ifstream in(source() / "skills" / "person" / file);
  const json d = json::parse(in);
  skills::SkillBinding b{d.at("name"), source() / d.at("behaviour").get<std::string>(), d.at("arguments"), {}};
  for (const auto& x : extra) b.args.push_back(x);
  for (const auto& e : d.at("events")) {
    const std::string ends = e.value("ends", "none");
    b.events.push_back({e.value("from", e.at("name").get<std::string>()), e.at("name"),
                        ends == "success"   ? Then::succeed
                        : ends == "failure" ? Then::fail
                                            : Then::keep});
  }
  return b;
}

constexpr double kKeep = 2.0;        // follow.json's keep distance, to the shirt's front
constexpr double kTorsoHalf = 0.12;  // the simulated torso is 0.24 m deep
constexpr double kUntil = 66;        // 64 s of following (Anna walks on to 75.9 s)

struct Sample {
  double t, distance;  // true distance from the base origin to Anna's shirt front
};

TEST(PersonFollow, StartupThenFollowThroughTheCorridorWithAnOcclusion) {
  auto loaded = sim::load_scenario(source() / "tests" / "data" / "scenarios" / "person_follow.json");
  for (const auto& e : loaded.errors) ADD_FAILURE() << format(e);
  auto world = std::make_shared<sim::World>(std::move(loaded.scenario));
  sim::register_world("sim", world);
  const fs::path base = source() / "graphs" / "behaviours" / "robot.json";
  LoadResult g = load_graph_file(base);
  if (g.ok()) g.errors = validate_graph(g.graph, registry());
  for (const auto& e : g.errors) ADD_FAILURE() << format(e);
  Runtime rt(registry(), std::move(g.graph), RunOptions{.deterministic = true});
  std::vector<SkillEvent> events;
  std::vector<Event> said;
  std::vector<Sample> samples;
  {
    skills::SkillServer server(rt, base);
    // A test-only placeholder: the 160 x 120 cameras of the scenario. (The base's hw.speech says
    // nothing aloud by default: no sound device in CI.)
    server.declare(binding("startup-person.json", {}));
    server.declare(binding("follow-person.json", {"robot"}));
    const std::string robot = (source() / "tests" / "data" / "robots" / "b21_160.json").string();
    rt.bus().subscribe({"speech.said"}, {}, [&](const Event& e) { said.push_back(e); });

    std::string person;
    bool following = false;
    rt.on_boundary([&](int64_t waves) {
      if (waves == 1) {
        auto r = server.activate("startup-person", json::object());
        ASSERT_TRUE(r.ok) << r.message;
      }
      if (!person.empty() && !following) {
        auto r = server.activate("follow-person", json{{"personid", person}, {"robot", robot}});
        ASSERT_TRUE(r.ok) << r.message;
        following = true;
      }
      for (auto& e : server.take_events()) {
        if (e.name == "person.model") person = e.payload.value("id", "");
        events.push_back(std::move(e));
      }
      auto s = server.settle();
      EXPECT_TRUE(s.ok) << s.message;
    });
    rt.on_wave([&](const WaveMeta& m) {
      if (m.stamp >= kUntil) {
        rt.stop();
        return;
      }
      if (m.source != "cam") return;
      sim::RobotState r = world->robot_at(m.stamp);
      auto anna = world->person_at(1, m.stamp);
      if (!anna) anna = world->person_at(0, m.stamp);
      ASSERT_TRUE(anna.has_value());
      samples.push_back({m.stamp, std::hypot(anna->pos.x() - r.pose.x, anna->pos.y() - r.pose.y) - kTorsoHalf});
    });
    rt.run();
  }
  for (const auto& e : world->take_device_events())
    ADD_FAILURE() << e.name << " at " << e.at << " s: " << e.payload.dump();
  sim::unregister_world("sim");

  auto find = [&](const std::string& name) -> const SkillEvent* {
    for (const auto& e : events)
      if (e.name == name) return &e;
    return nullptr;
  };
  // Startup: the robot asked, then built the model and named the person.
  ASSERT_FALSE(said.empty());
  EXPECT_NE(said.front().payload.value("text", "").find("stand in front of me"), std::string::npos);
  const SkillEvent* model = find("person.model");
  ASSERT_TRUE(model) << "no person.model";
  EXPECT_EQ(model->skill, "startup-person");
  EXPECT_EQ(model->end, SkillEvent::End::succeeded);
  EXPECT_GE(model->stamp, said.front().stamp + 2.0);  // after the 2 s to step into the region
  EXPECT_FALSE(model->payload.value("id", "").empty());

  // The occlusion: Ben hides Anna's shirt around t = 30 s.
  const SkillEvent* lost = find("person.lost");
  const SkillEvent* found = find("person.found");
  ASSERT_TRUE(lost) << "no person.lost";
  ASSERT_TRUE(found) << "no person.found";
  EXPECT_EQ(lost->skill, "follow-person");
  EXPECT_EQ(lost->end, SkillEvent::End::none);  // informational: the skill goes on
  EXPECT_NEAR(lost->stamp, 30, 1.5);
  EXPECT_GT(found->stamp, lost->stamp);
  EXPECT_LT(found->stamp - lost->stamp, 2.0);
  int lost_count = 0;
  for (const auto& e : events) lost_count += e.name == "person.lost";
  EXPECT_EQ(lost_count, 1) << "only Ben's crossing hides Anna";

  // Following: at least 60 s of it, the distance within ±30 % of the keep distance once the robot
  // has closed up (Anna walks off at t = 3 s from 1.5 m; the robot starts after the model).
  ASSERT_FALSE(samples.empty());
  EXPECT_GE(samples.back().t - model->stamp, 60);
  double worst = 0, sum = 0, worst_t = 0;
  int n = 0;
  for (const auto& s : samples) {
    if (s.t < 10) continue;
    const double err = (s.distance - kKeep) / kKeep;
    if (std::abs(err) > std::abs(worst)) {
      worst = err;
      worst_t = s.t;
    }
    sum += err;
    ++n;
  }
  ASSERT_GT(n, 0);
  std::printf(
      "person-follow: model at %.1f s, lost at %.1f s, found at %.1f s; distance error over %.0f s: "
      "mean %+.1f %%, worst %+.1f %% at %.1f s\n",
      model->stamp, lost->stamp, found->stamp, samples.back().t - 10, 100 * sum / n, 100 * worst, worst_t);
  EXPECT_LE(std::abs(worst), 0.30) << "at t = " << worst_t << " s";
  RecordProperty("worst_distance_error", std::to_string(worst));
}

}  // namespace
}  // namespace fovea::testing
