// skills/skill_server: activation composes the desired graph from the base and the active
// behaviours and applies it in one transaction between two waves; node events become skill
// events by the skill's rules; an ended skill leaves the graph at the next settle(); two skills
// configuring one node differently are a conflict that changes nothing.

#include "skills/skill_server.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "tests/cli/temp_dir.hpp"
#include "tests/support/graph_fixture.hpp"

namespace fovea::testing {
namespace {

namespace fs = std::filesystem;
using skills::EventRule;
using skills::SkillBinding;
using skills::SkillEvent;
using skills::SkillServer;

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

class SkillServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Collector::get().reset();
    // The robot: a source and a sink, always running.
    write(dir_.path() / "base.json", R"({"fovea": 1, "name": "base", "nodes": {
        "cam": {"type": "test.counter", "params": {"count": 40}},
        "log": {"type": "test.collect", "params": {"name": "base"}}},
      "edges": [["cam.out", "log.in"]]})");
    // A search: fires `found` at the packet named by its argument.
    write(dir_.path() / "search.json", R"({"fovea": 1, "name": "search", "include": ["base.json"],
      "args": {"at": 0, "what": "none"}, "nodes": {
        "classify": {"type": "test.signal", "params": {"event": "object.found", "at": "${at}", "tag": "${what}"}},
        "seen": {"type": "test.collect", "params": {"name": "search"}}},
      "edges": [["cam.out", "classify.in"], ["classify.out", "seen.in"]]})");
    // Another skill that wants the classifier configured its own way.
    write(dir_.path() / "other.json", R"({"fovea": 1, "nodes": {
        "classify": {"type": "test.signal", "params": {"event": "x", "at": 1}}},
      "edges": [["cam.out", "classify.in"]]})");
  }

  std::unique_ptr<Runtime> runtime() {
    LoadResult r = load_graph_file(dir_.path() / "base.json");
    if (r.ok()) r.errors = validate_graph(r.graph, test_registry());
    for (const auto& e : r.errors) ADD_FAILURE() << format(e);
    return std::make_unique<Runtime>(test_registry(), std::move(r.graph), RunOptions{.deterministic = true});
  }

  SkillBinding search() const {
    return {"search-object",
            dir_.path() / "search.json",
            {"at", "what"},
            {{"object.found", "search.finished", EventRule::Then::succeed}}};
  }

  test::TempDir dir_{"fovea-skills"};
};

TEST_F(SkillServerTest, ASearchRunsBetweenTwoWavesAndEndsWithItsEvent) {
  auto rt = runtime();
  SkillServer server(*rt, dir_.path() / "base.json");
  server.declare(search());
  std::vector<SkillEvent> events;
  std::vector<std::string> log;
  rt->on_boundary([&](int64_t waves) {
    if (waves == 5) {
      auto r = server.activate("search-object", json::array({12, "red ball"}));
      ASSERT_TRUE(r.ok) << r.message;
      EXPECT_EQ(r.activation, 1u);
      EXPECT_EQ(r.tx.diff["added"], json::array({"classify", "seen"}));
    }
    for (auto& e : server.take_events()) events.push_back(e);
    auto s = server.settle();
    ASSERT_TRUE(s.ok) << s.message;
    if (!s.tx.diff.empty()) log.push_back(std::to_string(waves) + " " + s.tx.diff["removed"].dump());
  });
  rt->run();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].skill, "search-object");
  EXPECT_EQ(events[0].name, "search.finished");
  EXPECT_EQ(events[0].node, "classify");
  EXPECT_EQ(events[0].payload["tag"], "red ball");
  EXPECT_EQ(events[0].end, SkillEvent::End::succeeded);
  // Ended after the wave of packet 12, removed at that boundary: the search saw packets 5..12.
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0], "13 [\"classify\",\"seen\"]");
  EXPECT_EQ(Collector::get().packets("search").size(), 8u);
  EXPECT_EQ(Collector::get().packets("base").size(), 40u);  // the base never missed a frame
  EXPECT_TRUE(server.active().empty());
}

TEST_F(SkillServerTest, ArgumentsAreCheckedBeforeAnythingChanges) {
  auto rt = runtime();
  SkillServer server(*rt, dir_.path() / "base.json");
  server.declare(search());
  const uint64_t epoch = rt->epoch();
  EXPECT_NE(server.activate("nope", json::array()).message.find("no skill \"nope\""), std::string::npos);
  EXPECT_NE(server.activate("search-object", json::array({1})).message.find("takes 2 argument(s), got 1"),
            std::string::npos);
  EXPECT_NE(server.activate("search-object", json{{"colour", "red"}}).message.find("no argument \"colour\""),
            std::string::npos);
  auto r = server.activate("search-object", json{{"at", "soon"}});  // not an integer: the graph says so
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("at"), std::string::npos) << r.message;
  EXPECT_EQ(rt->epoch(), epoch);
  EXPECT_TRUE(server.active().empty());
}

TEST_F(SkillServerTest, TwoSkillsConfiguringOneNodeDifferentlyConflict) {
  auto rt = runtime();
  SkillServer server(*rt, dir_.path() / "base.json");
  server.declare(search());
  server.declare({"other", dir_.path() / "other.json", {}, {}});
  ASSERT_TRUE(server.activate("search-object", json::array({3, "x"})).ok);
  const std::string before = rt->graph_json().dump();
  auto r = server.activate("other", json::array());
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("node \"classify\" is configured differently by the active skill search-object"),
            std::string::npos)
      << r.message;
  EXPECT_EQ(rt->graph_json().dump(), before);
  EXPECT_EQ(server.active().size(), 1u);
  ASSERT_TRUE(server.deactivate(server.active()[0]).ok);
  EXPECT_EQ(rt->graph().nodes.size(), 2u);  // the base alone
  EXPECT_FALSE(server.deactivate(99).ok);
}

TEST_F(SkillServerTest, ASkillThatConfiguresABaseNodeOwnsItWhileActive) {
  write(dir_.path() / "tune.json", R"({"fovea": 1, "nodes": {
      "cam": {"type": "test.counter", "params": {"count": 40}},
      "log": {"type": "test.collect", "params": {"name": "tuned"}}}})");
  auto rt = runtime();
  SkillServer server(*rt, dir_.path() / "base.json");
  server.declare({"tune", dir_.path() / "tune.json", {}, {}});
  auto r = server.activate("tune", json());
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(*rt->param("log", "name"), "tuned");
  ASSERT_TRUE(server.deactivate_all().ok);
  EXPECT_EQ(*rt->param("log", "name"), "base");  // the base's own configuration is back
}

}  // namespace
}  // namespace fovea::testing

namespace fovea::testing {
namespace {

// A behaviour hears the base nodes it wires to (say feeds the base's hw.speech and ends on its
// speech.said); a behaviour that does not wire to a base node does not get its events.
TEST(SkillServerBase, ABehaviourHearsTheBaseNodesItWiresTo) {
  Collector::get().reset();
  test::TempDir dir{"fovea-skills"};
  write(dir.path() / "base.json", R"({"fovea": 1, "name": "base", "nodes": {
      "cam": {"type": "test.counter", "params": {"count": 30}},
      "bell": {"type": "test.signal", "params": {"event": "bell.rang", "at": 9}}},
    "edges": [["cam.out", "bell.in"]]})");
  write(dir.path() / "listen.json", R"({"fovea": 1, "nodes": {
      "ear": {"type": "test.collect", "params": {"name": "ear"}}},
    "edges": [["bell.out", "ear.in"]]})");
  write(dir.path() / "deaf.json", R"({"fovea": 1, "nodes": {
      "eye": {"type": "test.collect", "params": {"name": "eye"}}},
    "edges": [["cam.out", "eye.in"]]})");
  LoadResult r = load_graph_file(dir.path() / "base.json");
  ASSERT_TRUE(r.ok());
  r.errors = validate_graph(r.graph, test_registry());
  ASSERT_TRUE(r.errors.empty()) << format(r.errors.front());
  Runtime rt(test_registry(), r.graph, RunOptions{.deterministic = true});
  SkillServer server(rt, std::move(r.graph));  // a base given as loaded
  server.declare({"listen", dir.path() / "listen.json", {}, {{"bell.rang", "heard", EventRule::Then::succeed}}});
  server.declare({"deaf", dir.path() / "deaf.json", {}, {{"bell.rang", "heard", EventRule::Then::succeed}}});
  std::vector<SkillEvent> events;
  rt.on_boundary([&](int64_t waves) {
    if (waves == 2) {
      for (const char* s : {"listen", "deaf"}) {
        auto a = server.activate(s, json::array());
        ASSERT_TRUE(a.ok) << a.message;
      }
    }
    for (auto& e : server.take_events()) events.push_back(e);
    ASSERT_TRUE(server.settle().ok);
  });
  rt.run();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].skill, "listen");
  EXPECT_EQ(events[0].node, "bell");
  EXPECT_EQ(events[0].end, SkillEvent::End::succeeded);
  ASSERT_EQ(server.active().size(), 1u) << "deaf never ends";
}

TEST(SkillServerBase, ABaseThatDoesNotLoadFailsEveryActivationWithTheReason) {
  test::TempDir dir{"fovea-skills"};
  write(dir.path() / "base.json", R"({"fovea": 1, "nodes": {"cam": )");
  write(dir.path() / "deaf.json",
        R"({"fovea": 1, "nodes": {"cam": {"type": "test.counter", "params": {"count": 3}}}})");
  LoadResult r = load_graph_file(dir.path() / "deaf.json");
  ASSERT_TRUE(r.ok());
  r.errors = validate_graph(r.graph, test_registry());
  ASSERT_TRUE(r.errors.empty()) << format(r.errors.front());
  Runtime rt(test_registry(), r.graph, RunOptions{.deterministic = true});
  SkillServer server(rt, dir.path() / "base.json");
  server.declare({"deaf", dir.path() / "deaf.json", {}, {}});
  auto a = server.activate("deaf", json::array());
  EXPECT_FALSE(a.ok);
  EXPECT_NE(a.message.find("base behaviour: "), std::string::npos) << a.message;
  EXPECT_NE(a.message.find("base.json:1:"), std::string::npos) << a.message;
}

}  // namespace
}  // namespace fovea::testing
