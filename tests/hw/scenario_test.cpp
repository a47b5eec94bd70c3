// Scenario and robot description files: the shipped ones load without a problem; a bad one is
// reported with the file, the JSON pointer (or line and column for syntax) and never crashes.
#include <gtest/gtest.h>

#include "hw/sim/world.hpp"
#include "tests/hw/hw_test_support.hpp"

namespace fovea::testing {
namespace {

sim::ScenarioResult load(const std::string& text) {
  return sim::load_scenario_text(text, "bad.json", source_dir() / "graphs" / "scenarios");
}

bool has_error(const sim::ScenarioResult& r, const std::string& pointer, const std::string& words) {
  for (const auto& e : r.errors)
    if (e.pointer == pointer && e.message.find(words) != std::string::npos) return true;
  std::string all;
  for (const auto& e : r.errors) all += format(e) + "\n";
  ADD_FAILURE() << "no error at " << pointer << " mentioning \"" << words << "\"; got:\n" << all;
  return false;
}

TEST(SimScenario, ShippedScenariosLoad) {
  for (const char* name : {"office", "corridor", "stock"}) {
    auto r = sim::load_scenario(source_dir() / "graphs" / "scenarios" / (std::string(name) + ".json"));
    for (const auto& e : r.errors) ADD_FAILURE() << format(e);
    EXPECT_EQ(r.scenario.name, name);
    EXPECT_EQ(r.scenario.robot.name, "b21");
    EXPECT_EQ(r.scenario.robot.left.width, 640);
    EXPECT_FALSE(r.scenario.walls.empty());
  }
}

TEST(SimScenario, CorridorHasTwoPersonsInSimilarShirtsCrossing) {
  auto r = sim::load_scenario(source_dir() / "graphs" / "scenarios" / "corridor.json");
  ASSERT_TRUE(r.ok());
  sim::World w(r.scenario);
  ASSERT_EQ(r.scenario.persons.size(), 2u);
  auto a = r.scenario.persons[0].shirt[0], b = r.scenario.persons[1].shirt[0];
  EXPECT_LT((a - b).norm(), 0.25) << "shirts should be similar";
  // Their order along the corridor flips: they cross.
  double first = 0, last = 0;
  bool seen = false;
  for (double t = 0; t <= r.scenario.duration; t += 0.5) {
    auto p = w.person_at(0, t), q = w.person_at(1, t);
    if (!p || !q) continue;
    double d = p->pos.x() - q->pos.x();
    if (!seen) first = d, seen = true;
    last = d;
  }
  ASSERT_TRUE(seen) << "the two persons are never in the corridor together";
  EXPECT_LT(first * last, 0);
}

TEST(SimScenario, SyntaxErrorHasLineAndColumn) {
  auto r = load("{\"fovea_scenario\": 1,\n  \"name\": \"x\",,\n}");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors[0].line, 2);
  EXPECT_GT(r.errors[0].column, 0);
}

TEST(SimScenario, DuplicateKeyIsAnError) {
  auto r = load(R"({"fovea_scenario": 1, "name": "a", "name": "b"})");
  EXPECT_FALSE(r.ok());
}

TEST(SimScenario, EveryProblemIsNamedByPointer) {
  auto r = load(R"({"fovea_scenario": 2, "name": "bad", "colour": 1,
    "robot": {"description": "../robots/no_such_robot.json"},
    "camera": {"rate": -3},
    "world": {"objects": [{"type": "sofa", "pos": [1, 1]}, {"type": "ball", "pos": [1], "color": "chartreuse"}],
              "persons": [{"name": "p", "path": []}]},
    "events": [{"at": 3, "do": "light_off", "light": "lamp9"}, {"at": 1, "do": "explode"}]})");
  ASSERT_FALSE(r.ok());
  has_error(r, "/fovea_scenario", "version 1");
  has_error(r, "/colour", "unknown key");
  has_error(r, "/camera/rate", "out of range");
  has_error(r, "/world/objects/0/type", "not one of");
  has_error(r, "/world/objects/1/pos", "array of 2 numbers");
  has_error(r, "/world/objects/1/color", "not a colour name");
  has_error(r, "/world/persons/0/path", "at least one waypoint");
  has_error(r, "/events/0/light", "no light named");
  has_error(r, "/events/1/do", "not one of");
  bool robot_file = false;
  for (const auto& e : r.errors) robot_file = robot_file || e.file.find("no_such_robot.json") != std::string::npos;
  EXPECT_TRUE(robot_file);
}

TEST(SimScenario, NotAnObjectDoesNotCrash) {
  for (const char* text : {"[]", "42", "null", R"({"fovea_scenario": 1, "name": "x", "world": []})",
                           R"({"fovea_scenario": 1, "name": "x", "world": {"rooms": {}}})",
                           R"({"fovea_scenario": 1, "name": "x", "robot": {"start": [1, 2]}})"}) {
    auto r = load(text);
    EXPECT_FALSE(r.ok()) << text;
  }
}

TEST(SimScenario, DoorsCutWalls) {
  sim::Scenario s = scenario_from(dark_world("", R"(, "rooms": [{"name": "r", "min": [0, 0], "max": [4, 3]}],
      "doors": [{"at": [4, 1.5], "width": 1.0}])"));
  EXPECT_EQ(s.walls.size(), 5u);  // four walls, the east one in two pieces
}

}  // namespace
}  // namespace fovea::testing
