// Transactions on a running graph (DESIGN §6, issue 3): all or nothing, prepare off the hot path,
// no torn frames, no lost frames, failure isolation, command deadlines and the emergency stop.
#include <gtest/gtest.h>

#include <random>
#include <thread>

#include "engine/transaction.hpp"
#include "tests/support/graph_fixture.hpp"

namespace fovea::testing {
namespace {

std::vector<Edit> edits(const json& j) {
  Diagnostics errors;
  auto e = parse_edits(j, "/edits", errors);
  for (const auto& d : errors) ADD_FAILURE() << format(d);
  return e ? *e : std::vector<Edit>{};
}

class TransactionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Collector::get().reset();
    ActuatorLog::get().reset();
  }
};

constexpr const char* kChain = R"({"fovea": 1, "nodes": {
    "src": {"type": "test.counter", "params": {"count": 20}},
    "a": {"type": "test.stamp", "params": {"tag": "a0"}},
    "sink": {"type": "test.collect", "params": {"name": "main"}}},
  "edges": [["src.out", "a.in"], ["a.out", "sink.in"]]})";

TEST_F(TransactionTest, ParseEditReportsEveryProblemWithItsPointer) {
  Diagnostics errors;
  auto e = parse_edits(json::parse(R"([{"op": "connect", "from": "a"}, {"op": "nope"}, {"op": "set_param", "node": "a",
      "param": "x", "value": 1, "extra": 2}, 7])"), "/edits", errors);
  EXPECT_FALSE(e);
  ASSERT_GE(errors.size(), 4u);
  EXPECT_EQ(errors[0].pointer, "/edits/0/from");
  EXPECT_EQ(errors[1].pointer, "/edits/0");  // missing "to"
  EXPECT_NE(errors[2].message.find("unknown edit \"nope\""), std::string::npos);
  EXPECT_EQ(errors[3].pointer, "/edits/2/extra");
  EXPECT_EQ(errors.back().pointer, "/edits/3");
}

TEST_F(TransactionTest, FifthEditInvalidLeavesTheGraphByteIdentical) {
  Runtime rt(test_registry(), graph_from(kChain), {.deterministic = true});
  const std::string before = rt.graph_json().dump();
  TxResult r = rt.transact(edits(R"([
      {"op": "add_node", "id": "b", "type": "test.stamp", "params": {"tag": "b"}},
      {"op": "disconnect", "from": "a.out", "to": "sink.in"},
      {"op": "connect", "from": "a.out", "to": "b.in"},
      {"op": "connect", "from": "b.out", "to": "sink.in"},
      {"op": "set_param", "node": "b", "param": "k", "value": "not a number"}])"_json));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.failed_edit, 4);
  EXPECT_EQ(r.code, "invalid_graph");
  ASSERT_FALSE(r.errors.empty());
  EXPECT_EQ(r.errors[0].pointer, "/edits/4/value");
  EXPECT_NE(r.message().find("edit 4 failed"), std::string::npos) << r.message();
  EXPECT_EQ(rt.graph_json().dump(), before);
  EXPECT_EQ(rt.epoch(), 1u);
}

TEST_F(TransactionTest, ConfigureThatThrowsLeavesTheGraphByteIdentical) {
  Runtime rt(test_registry(), graph_from(kChain), {.deterministic = true});
  const std::string before = rt.graph_json().dump();
  TxResult r = rt.transact(edits(R"([
      {"op": "set_param", "node": "a", "param": "tag", "value": "changed"},
      {"op": "add_node", "id": "x", "type": "test.configfail"},
      {"op": "connect", "from": "src.out", "to": "x.in"}])"_json));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.failed_edit, 1);
  ASSERT_FALSE(r.errors.empty());
  EXPECT_NE(r.errors[0].message.find("configure failed: cannot open the model file"), std::string::npos);
  EXPECT_EQ(rt.graph_json().dump(), before);
  rt.run();  // and the old graph runs as before
  ASSERT_EQ(Collector::get().packets("main").size(), 20u);
  EXPECT_EQ(Collector::get().packets("main")[0].as<JsonValue>().value["trail"][0][1], "a0/0");
}

TEST_F(TransactionTest, ActivateThatThrowsRollsBackEveryEarlierStep) {
  // Running (a live source, so the commit happens while frames flow).
  GraphSpec g = graph_from(R"({"fovea": 1, "nodes": {
      "src": {"type": "test.live", "params": {"period": 0.001}},
      "a": {"type": "test.stamp", "params": {"tag": "a0"}},
      "sink": {"type": "test.collect", "params": {"name": "main"}}},
    "edges": [["src.out", "a.in"], ["a.out", "sink.in"]]})");
  Runtime live(test_registry(), g, {.threads = 2});
  live.start();
  Collector::get().wait_for("main", 3);
  const std::string before = live.graph_json().dump();
  TxResult r = live.transact(edits(R"([
      {"op": "set_param", "node": "a", "param": "tag", "value": "a1"},
      {"op": "add_node", "id": "x", "type": "test.configfail", "params": {"fail": false, "fail_activate": true}},
      {"op": "connect", "from": "src.out", "to": "x.in"}])"_json));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.failed_edit, 1);
  EXPECT_EQ(live.graph_json().dump(), before);
  size_t n = Collector::get().packets("main").size();
  Collector::get().wait_for("main", n + 3);
  live.stop();
  live.wait();
  // a's update was undone: every packet still carries the old generation.
  for (const auto& p : Collector::get().packets("main"))
    EXPECT_EQ(p.as<JsonValue>().value["trail"][0][1], "a0/0");
}

TEST_F(TransactionTest, DryRunReportsTheDiffAndChangesNothing) {
  Runtime rt(test_registry(), graph_from(kChain), {.deterministic = true});
  const std::string before = rt.graph_json().dump();
  TxOptions o;
  o.dry_run = true;
  TxResult r = rt.transact(edits(R"([{"op": "set_param", "node": "a", "param": "k", "value": 3},
      {"op": "set_param", "node": "a", "param": "tag", "value": "t"}])"_json), o);
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(r.dry_run);
  EXPECT_EQ(r.diff["replaced"], json::array({"a"}));  // k is not dynamic: a new instance
  EXPECT_EQ(rt.graph_json().dump(), before);
  r = rt.transact(edits(R"([{"op": "set_param", "node": "a", "param": "tag", "value": "t"}])"_json), o);
  EXPECT_EQ(r.diff["updated"][0]["node"], "a");  // tag is dynamic: update() keeps the instance
  EXPECT_EQ(r.diff["updated"][0]["params"], json({{"tag", "t"}}));
}

// A skill passes its arguments to its behaviour file as placeholder values of one apply edit;
// they fill that graph only and do not stay with the running graph.
TEST_F(TransactionTest, ApplyFillsPlaceholdersFromItsArgs) {
  Runtime rt(test_registry(), graph_from(kChain), {.deterministic = true});
  const json behaviour = json::parse(R"({"fovea": 1, "args": {"tag": "default"}, "nodes": {
      "src": {"type": "test.counter", "params": {"count": 20}},
      "a": {"type": "test.stamp", "params": {"tag": "${tag}"}},
      "sink": {"type": "test.collect", "params": {"name": "main"}}},
    "edges": [["src.out", "a.in"], ["a.out", "sink.in"]]})");
  TxResult r = rt.transact(edits(json::array({{{"op", "apply"}, {"graph", behaviour}, {"args", {{"tag", "red"}}}}})));
  ASSERT_TRUE(r.ok) << r.message();
  EXPECT_EQ(r.diff["updated"][0]["params"], json({{"tag", "red"}}));
  EXPECT_EQ(*rt.param("a", "tag"), "red");
  r = rt.transact(edits(json::array({{{"op", "apply"}, {"graph", behaviour}}})));
  ASSERT_TRUE(r.ok) << r.message();
  EXPECT_EQ(*rt.param("a", "tag"), "default");  // the earlier args did not stay
  Diagnostics errors;
  EXPECT_FALSE(parse_edit(json::parse(R"({"op": "apply", "path": "x.json", "args": [1]})"), "/e", errors));
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(errors[0].pointer, "/e/args");
}

TEST_F(TransactionTest, ResourceClaimedTwiceIsAConflict) {
  Runtime rt(test_registry(), graph_from(R"({"fovea": 1, "nodes": {
      "src": {"type": "test.counter"}, "m1": {"type": "test.actuator", "params": {"device": "ptu"}}},
      "edges": [["src.out", "m1.cmd"]]})"), {.deterministic = true});
  TxResult r = rt.transact(edits(R"([{"op": "add_node", "id": "m2", "type": "test.actuator", "params": {"device": "ptu"}},
      {"op": "connect", "from": "src.out", "to": "m2.cmd"}])"_json));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.code, "conflict");
  ASSERT_FALSE(r.errors.empty());
  EXPECT_NE(r.errors[0].message.find("resource \"actuator:ptu\" is claimed by nodes m1 and m2"), std::string::npos)
      << r.errors[0].message;
}

TEST_F(TransactionTest, CommitBumpsTheEpochAndAnnouncesTheDiff) {
  Runtime rt(test_registry(), graph_from(kChain), {.deterministic = true});
  std::vector<Event> changes;
  rt.bus().subscribe({"graph.changed"}, {}, [&](const Event& e) { changes.push_back(e); });
  // A rewire script on the driver's boundary hook: at wave 10, insert b between a and the sink.
  rt.on_boundary([&](int64_t waves) {
    if (waves != 10) return;
    TxResult r = rt.transact(edits(R"([
        {"op": "add_node", "id": "b", "type": "test.stamp", "params": {"tag": "b"}},
        {"op": "disconnect", "from": "a.out", "to": "sink.in"},
        {"op": "connect", "from": "a.out", "to": "b.in"},
        {"op": "connect", "from": "b.out", "to": "sink.in"}])"_json));
    EXPECT_TRUE(r.ok) << r.message();
  });
  rt.run();
  auto got = Collector::get().packets("main");
  ASSERT_EQ(got.size(), 20u);
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].meta().seq, static_cast<int64_t>(i));
    EXPECT_EQ(got[i].meta().epoch, i < 10 ? 1u : 2u);
    EXPECT_EQ(got[i].as<JsonValue>().value["trail"].size(), i < 10 ? 1u : 2u);
  }
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].epoch, 2u);
  EXPECT_EQ(changes[0].payload["added"], json::array({"b"}));
  EXPECT_EQ(changes[0].payload["connected"], json::array({"a.out->b.in", "b.out->sink.in"}));
  EXPECT_EQ(changes[0].payload["disconnected"], json::array({"a.out->sink.in"}));
}

// Issue 3, done-when 1b: the new node's configure() runs while the old graph keeps streaming.
TEST_F(TransactionTest, PrepareHappensOffTheHotPath) {
  TestGate::get("prep").reset();
  Runtime rt(test_registry(), graph_from(R"({"fovea": 1, "nodes": {
      "src": {"type": "test.counter", "params": {"count": 1000000}},
      "sink": {"type": "test.collect", "params": {"name": "main"}}},
    "edges": [["src.out", "sink.in"]]})"), {.threads = 2});
  rt.start();
  TxResult r;
  std::thread tx([&] {
    r = rt.transact(edits(R"([{"op": "add_node", "id": "slow", "type": "test.latch", "params": {"latch": "prep"}},
        {"op": "add_node", "id": "side", "type": "test.collect", "params": {"name": "side"}},
        {"op": "connect", "from": "src.out", "to": "slow.in"},
        {"op": "connect", "from": "slow.out", "to": "side.in"}])"_json));
  });
  TestGate::get("prep").wait_for_waiting(1);  // configure() is waiting on the latch
  const size_t at_prepare = Collector::get().packets("main").size();
  constexpr size_t kFurther = 200;
  Collector::get().wait_for("main", at_prepare + kFurther);  // old graph still streams
  TestGate::get("prep").allow(1);
  tx.join();
  EXPECT_TRUE(r.ok) << r.message();
  Collector::get().wait_for("side", 5);
  rt.stop();
  rt.wait();
  auto main = Collector::get().packets("main");
  ASSERT_GE(main.size(), at_prepare + kFurther);
  for (size_t i = 0; i < at_prepare + kFurther; ++i) EXPECT_EQ(main[i].meta().epoch, 1u) << i;
  auto side = Collector::get().packets("side");
  for (const auto& p : side) EXPECT_EQ(p.meta().epoch, 2u);
  // The first frame of the new epoch comes after the last one of the old, with no gap.
  for (size_t i = 0; i < main.size(); ++i) EXPECT_EQ(main[i].meta().seq, static_cast<int64_t>(i));
}

// Issue 3, done-when 1: ≥ 5,000 frames from a file source, ≥ 1,000 transactions of every kind in
// random order (fixed seed); the generation-stamp oracle finds no torn and no lost frame.
TEST_F(TransactionTest, SoakFindsNoTornAndNoLostFrames) {
  constexpr int kFrames = 5000, kTransactions = 1000;
  Runtime rt(test_registry(), graph_from(R"({"fovea": 1, "nodes": {
      "src": {"type": "test.counter", "params": {"count": 100000000}},
      "a": {"type": "test.stamp", "params": {"tag": "a"}},
      "b": {"type": "test.stamp", "params": {"tag": "b"}},
      "sink": {"type": "test.collect", "params": {"name": "main"}}},
    "edges": [["src.out", "a.in"], ["a.out", "b.in"], ["b.out", "sink.in"]]})"),
             {.threads = 2, .max_in_flight = 3});
  std::map<uint64_t, json> graph_at;  // epoch → the graph it ran
  graph_at[rt.epoch()] = rt.graph_json();
  rt.start();
  std::mt19937 rng(20261214);
  int committed = 0, middle = 0, side = 0;
  for (int t = 0; committed < kTransactions || Collector::get().packets("main").size() < kFrames; ++t) {
    json e;
    std::string tag = "g" + std::to_string(t);
    switch (rng() % 6) {
      case 0:  // dynamic parameter: update() on the running instance
        e = {{{"op", "set_param"}, {"node", rng() % 2 ? "a" : "b"}, {"param", "tag"}, {"value", tag}}};
        break;
      case 1:  // static parameter: a new instance replaces the old one
        e = {{{"op", "set_param"}, {"node", rng() % 2 ? "a" : "b"}, {"param", "k"}, {"value", t}}};
        break;
      case 2:  // insert or take out a node in the middle of the path (connect/disconnect)
        if (middle) {
          e = json::parse(R"([{"op": "remove_node", "id": "m"}, {"op": "connect", "from": "a.out", "to": "b.in"}])");
        } else {
          e = json::parse(R"([{"op": "disconnect", "from": "a.out", "to": "b.in"},
              {"op": "add_node", "id": "m", "type": "test.stamp"},
              {"op": "connect", "from": "a.out", "to": "m.in"}, {"op": "connect", "from": "m.out", "to": "b.in"}])");
          e[1]["params"] = {{"tag", tag}};
        }
        middle = !middle;
        break;
      case 3:  // add or remove a side branch
        if (side) {
          e = json::parse(R"([{"op": "remove_node", "id": "s"}, {"op": "remove_node", "id": "ssink"}])");
        } else {
          e = json::parse(R"([{"op": "add_node", "id": "s", "type": "test.stamp"},
              {"op": "add_node", "id": "ssink", "type": "test.collect", "params": {"name": "side"}},
              {"op": "connect", "from": "a.out", "to": "s.in"}, {"op": "connect", "from": "s.out", "to": "ssink.in"}])");
        }
        side = !side;
        break;
      case 4: {  // a whole desired graph
        json g = rt.graph_json();
        g["nodes"]["a"]["params"]["tag"] = tag;
        g["nodes"]["b"]["params"]["k"] = t;
        e = {{{"op", "apply"}, {"graph", g}}};
        break;
      }
      default:  // an invalid transaction: nothing may change
        e = {{{"op", "set_param"}, {"node", "a"}, {"param", "tag"}, {"value", tag}}, {{"op", "remove_node"}, {"id", "nope"}}};
        break;
    }
    TxResult r = rt.transact(edits(e));
    if (e.size() == 2 && e[1].value("id", "") == "nope") {
      ASSERT_FALSE(r.ok);
      continue;
    }
    ASSERT_TRUE(r.ok) << r.message() << " for " << e.dump();
    graph_at[r.epoch] = rt.graph_json();
    ++committed;
  }
  rt.stop();
  rt.wait();

  // The oracle: each packet's trail is a path of its epoch's graph from the source to the sink,
  // and each node on it ran under that epoch's configuration of the node.
  auto main = Collector::get().packets("main");
  ASSERT_GE(main.size(), static_cast<size_t>(kFrames));
  int torn = 0, lost = 0;
  for (size_t i = 0; i < main.size(); ++i) {
    const WaveMeta& m = main[i].meta();
    if (m.seq != static_cast<int64_t>(i)) ++lost;
    const json& g = graph_at.at(m.epoch);
    std::string prev = "src";
    for (const auto& step : main[i].as<JsonValue>().value["trail"]) {
      std::string id = step[0];
      const json& params = g["nodes"].value(id, json::object()).value("params", json::object());
      std::string want = params.value("tag", "") + "/" + std::to_string(params.value("k", 0));
      bool edge = std::find(g["edges"].begin(), g["edges"].end(), json::array({prev + ".out", id + ".in"})) != g["edges"].end();
      if (!g["nodes"].contains(id) || step[1] != want || !edge) ++torn;
      prev = id;
    }
    if (std::find(g["edges"].begin(), g["edges"].end(), json::array({prev + ".out", "sink.in"})) == g["edges"].end()) ++torn;
  }
  EXPECT_EQ(torn, 0);
  EXPECT_EQ(lost, 0);
  EXPECT_GE(committed, kTransactions);
  EXPECT_GT(graph_at.size(), static_cast<size_t>(kTransactions));
}

// Issue 3, done-when 3: failures stay in their node and their wave.
TEST_F(TransactionTest, ThrowingEveryTenthFrameIsIsolated) {
  Runtime rt(test_registry(), graph_from(R"({"fovea": 1, "nodes": {
      "src": {"type": "test.counter", "params": {"count": 100}},
      "f": {"type": "test.fail", "params": {"every": 10}},
      "p": {"type": "test.stamp"},
      "fs": {"type": "test.collect", "params": {"name": "failing"}},
      "ps": {"type": "test.collect", "params": {"name": "other"}}},
    "edges": [["src.out", "f.in"], ["f.out", "fs.in"], ["src.out", "p.in"], ["p.out", "ps.in"]]})"),
             {.threads = 2});
  std::vector<Event> errors;
  std::mutex mu;
  rt.bus().subscribe({"node.error"}, {}, [&](const Event& e) {
    std::lock_guard lock(mu);
    errors.push_back(e);
  });
  rt.run();
  ASSERT_EQ(errors.size(), 10u);
  for (size_t i = 0; i < errors.size(); ++i) {
    EXPECT_EQ(errors[i].node, "f");
    EXPECT_EQ(errors[i].payload["wave"], 10 * i + 9);
  }
  EXPECT_EQ(Collector::get().packets("other").size(), 100u);   // the other branch is complete
  EXPECT_EQ(Collector::get().packets("failing").size(), 90u);  // the failed waves are skipped
  EXPECT_EQ(rt.describe("f")->at("stats").at("errors"), 10);
  EXPECT_EQ(rt.describe("f")->at("last_error"), "planned failure 10");
}

TEST_F(TransactionTest, ALifecycleRequestResetsAFailedNode) {
  Runtime rt(test_registry(), graph_from(R"({"fovea": 1, "nodes": {
      "src": {"type": "test.counter", "params": {"count": 20}},
      "f": {"type": "test.fail", "params": {"every": 10}},
      "fs": {"type": "test.collect", "params": {"name": "failing"}}},
    "edges": [["src.out", "f.in"], ["f.out", "fs.in"]]})"), {.deterministic = true});
  std::vector<std::string> seen;
  rt.on_boundary([&](int64_t waves) {
    if (waves == 9 || waves == 12) seen.push_back(rt.describe("f")->at("state"));
    if (waves != 12) return;
    TxResult r = rt.transact(edits(R"([{"op": "set_lifecycle", "node": "f", "state": "active"}])"_json));
    EXPECT_TRUE(r.ok) << r.message();
    EXPECT_EQ(r.diff["lifecycle"], json::parse(R"([{"node": "f", "state": "active"}])"));
    seen.push_back(rt.describe("f")->at("state"));
  });
  rt.run();
  EXPECT_EQ(seen, (std::vector<std::string>{"active", "error", "active"}));
  EXPECT_EQ(Collector::get().packets("failing").size(), 18u);  // it kept running after wave 9
}

// Actuator safety: a deadline lapse between behaviours takes the safe action once; an estop takes
// it at once and withholds commands until released.
TEST_F(TransactionTest, CommandDeadlineTakesTheSafeActionOnce) {
  // 8 Hz virtual frames: 0.125 s apart; the deadline (0.25 s) lapses two frames after the gate closes.
  Runtime rt(test_registry(), graph_from(R"({"fovea": 1, "nodes": {
      "src": {"type": "test.counter", "params": {"count": 30, "rate": 8}},
      "gate": {"type": "flow.gate"},
      "arm": {"type": "test.actuator"}},
    "edges": [["src.out", "gate.in"], ["gate.out", "arm.cmd"]]})"), {.deterministic = true});
  std::vector<Event> timeouts;
  rt.bus().subscribe({"command.timeout", "engine.estop*"}, {}, [&](const Event& e) { timeouts.push_back(e); });
  rt.on_boundary([&](int64_t waves) {
    if (waves == 10 || waves == 20) {
      json e = R"([{"op": "set_param", "node": "gate", "param": "open", "value": false}])"_json;
      e[0]["value"] = waves == 20;
      EXPECT_TRUE(rt.transact(edits(e)).ok);
    }
    if (waves == 25) rt.estop("test");
    if (waves == 28) rt.release_estop();
  });
  rt.run();
  auto log = ActuatorLog::get().lines();
  std::vector<std::string> safe;
  for (const auto& l : log)
    if (l.find(" safe ") != std::string::npos) safe.push_back(l);
  ASSERT_EQ(safe.size(), 2u) << ::testing::PrintToString(log);
  EXPECT_EQ(safe[0], "arm safe cmd");
  EXPECT_EQ(safe[1], "arm safe estop");
  ASSERT_GE(timeouts.size(), 2u);
  EXPECT_EQ(timeouts[0].name, "command.timeout");
  EXPECT_EQ(timeouts[0].payload["action"], "stop");
  EXPECT_NEAR(timeouts[0].stamp, 11 * 0.125, 1e-9);  // last command at frame 9 (t = 1.125 s) + 0.25 s
  EXPECT_EQ(timeouts[1].name, "engine.estop");
  // While estopped (waves 25–27) the actuator sees no command; after release it does again.
  EXPECT_NE(std::find(log.begin(), log.end(), "arm none"), log.end());
  EXPECT_EQ(log.back(), "arm cmd 29");
}

}  // namespace
}  // namespace fovea::testing
