// The control operations in process (ControlServer::handle, no socket) on a running Runtime with
// test nodes: envelope and error codes, the token, single edits as transactions, failed
// transactions that change nothing, forbidden paths, and subscriptions feeding the session queue.
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>

#include "engine/control_server.hpp"
#include "engine/runtime.hpp"
#include "tests/cli/temp_dir.hpp"
#include "tests/support/graph_fixture.hpp"

namespace fovea::control {
namespace {

using fovea::testing::graph_from;
using fovea::testing::test_registry;

constexpr const char* kGraph = R"({
  "fovea": 1,
  "name": "control-server-test",
  "nodes": {
    "src":  {"type": "test.live", "params": {"period": 0.002}},
    "pass": {"type": "test.pass"},
    "fail": {"type": "test.fail", "params": {"every": 5}},
    "sink": {"type": "test.collect", "params": {"name": "control-server-test"}}
  },
  "edges": [["src.out", "pass.in"], ["pass.out", "fail.in"], ["fail.out", "sink.in"]]
})";

class ControlServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    RunOptions o;
    o.threads = 2;
    o.keep_alive = true;
    rt = std::make_unique<Runtime>(test_registry(), graph_from(kGraph, tmp.path()), o);
    ServerOptions so;
    so.base_dir = tmp.path();
    so.token = "tok";
    server = std::make_unique<ControlServer>(*rt, test_registry(), so);
    session = server->open_session("test", false, [this] {
      std::lock_guard lock(mu);
      ++wakes;
      cv.notify_all();
    });
    rt->start();
  }
  void TearDown() override {
    server->close_session(*session);
    rt->stop();
    rt->wait();
  }
  json call(const std::string& op, const json& args = json::object()) {
    return server->handle(json{{"id", ++id}, {"op", op}, {"args", args}}, *session);
  }
  json ok(const std::string& op, const json& args = json::object()) {
    json r = call(op, args);
    EXPECT_EQ(r["ok"], true) << op << " → " << r.dump();
    EXPECT_EQ(r["id"], id);
    return r["result"];
  }
  json error(const std::string& op, const json& args = json::object()) {
    json r = call(op, args);
    EXPECT_EQ(r["ok"], false) << op << " → " << r.dump();
    return r["error"];
  }
  // Events from the session's queue until one named `name` arrived (waits on the wake-ups).
  bool wait_for_event(const std::string& name) {
    std::deque<Event> got;
    for (int rounds = 0; rounds < 1000; ++rounds) {
      // Count the wake-ups before draining: an event pushed after take() wakes again.
      int seen;
      {
        std::lock_guard lock(mu);
        seen = wakes;
      }
      session->events->take(got);
      for (const auto& e : got)
        if (e.name == name) return true;
      got.clear();
      std::unique_lock lock(mu);
      if (!cv.wait_for(lock, std::chrono::seconds(10), [&] { return wakes > seen; })) return false;
    }
    return false;
  }

  test::TempDir tmp{"fovea-ctlsrv"};
  std::unique_ptr<Runtime> rt;
  std::unique_ptr<ControlServer> server;
  std::unique_ptr<Session> session;
  std::mutex mu;
  std::condition_variable cv;
  int wakes = 0;
  int64_t id = 0;
};

TEST_F(ControlServerTest, HelloTellsTheVersionsAndTheOps) {
  json h = ok("hello");
  EXPECT_EQ(h["protocol"], kProtocolVersion);
  EXPECT_EQ(h["graph_format"], kGraphFormatVersion);
  EXPECT_EQ(h["engine"], FOVEA_VERSION);
  for (const char* op : {"hello",           "types.list",  "graph.get",     "graph.apply",      "tx",
                         "node.add",        "node.remove", "node.describe", "node.lifecycle",   "edge.connect",
                         "edge.disconnect", "param.get",   "param.set",     "events.subscribe", "events.unsubscribe",
                         "stats.get",       "stats.reset", "engine.pause",  "engine.resume",    "engine.step",
                         "engine.estop"})
    EXPECT_NE(std::find(h["ops"].begin(), h["ops"].end(), op), h["ops"].end()) << op;
}

TEST_F(ControlServerTest, UnknownOpsAndBadArgumentsAreNamed) {
  json e = error("param.gte");
  EXPECT_EQ(e["code"], "unknown_op");
  EXPECT_NE(e["message"].get<std::string>().find("param.get"), std::string::npos) << e;
  EXPECT_EQ(error("param.get", {{"node", 1}})["path"], "/args/node");
  EXPECT_EQ(error("param.set", {{"node", "pass"}, {"param", "x"}, {"value", 1}, {"dryrun", true}})["path"],
            "/args/dryrun");
  EXPECT_EQ(error("tx", {{"edits", json::array()}})["code"], "bad_request");
  json bad_edit = error("tx", {{"edits", {{{"op", "explode"}}}}});
  EXPECT_EQ(bad_edit["code"], "bad_request");
  EXPECT_EQ(bad_edit["path"].get<std::string>().rfind("/args/edits/0", 0), 0u) << bad_edit;
  EXPECT_EQ(error("engine.step", {{"waves", 0}})["code"], "bad_request");
  json line = json::parse(server->handle_line("{\"id\": 3, \"op\": ", *session));
  EXPECT_EQ(line["error"]["code"], "parse_error");
  EXPECT_TRUE(line["id"].is_null());
}

TEST_F(ControlServerTest, ASessionThatNeedsATokenGetsNothingBeforeHello) {
  auto tcp = server->open_session("tcp", true);
  auto req = [&](const json& args, const char* op = "hello") {
    return server->handle(json{{"id", 1}, {"op", op}, {"args", args}}, *tcp);
  };
  EXPECT_EQ(req({}, "graph.get")["error"]["code"], "unauthorized");
  EXPECT_EQ(req({})["error"]["code"], "unauthorized");
  EXPECT_EQ(req({{"token", "tok2"}})["error"]["code"], "unauthorized");
  EXPECT_EQ(req({{"token", "to"}})["error"]["code"], "unauthorized");
  EXPECT_EQ(req({{"token", "tok"}})["ok"], true);
  EXPECT_EQ(req({}, "graph.get")["ok"], true);
  server->close_session(*tcp);
}

TEST_F(ControlServerTest, SingleEditsAreTransactionsAndFailuresChangeNothing) {
  uint64_t epoch = rt->epoch();
  json r = ok("node.add", {{"id", "src2"}, {"type", "test.live"}, {"dry_run", true}});
  EXPECT_EQ(r["dry_run"], true);
  EXPECT_EQ(rt->epoch(), epoch);
  json tx = ok("tx", {{"edits", json::parse(R"([
      {"op": "add_node", "id": "pass2", "type": "test.pass"},
      {"op": "connect", "from": "src.out", "to": "pass2.in"}])")}});
  EXPECT_GT(tx["epoch"].get<uint64_t>(), epoch);
  json before = ok("graph.get");
  EXPECT_TRUE(before["graph"]["nodes"].contains("pass2"));

  json e = error("tx", {{"edits", json::parse(R"([
      {"op": "disconnect", "from": "src.out", "to": "pass2.in"},
      {"op": "remove_node", "id": "pass2"},
      {"op": "add_node", "id": "pass3", "type": "test.pass"},
      {"op": "connect", "from": "src.out", "to": "pass3.in"},
      {"op": "connect", "from": "pass3.out", "to": "nosuch.in"}])")}});
  EXPECT_TRUE(e["code"] == "invalid_graph" || e["code"] == "not_found") << e;
  EXPECT_EQ(e["failed_edit"], 4) << e;
  EXPECT_EQ(e["path"].get<std::string>().rfind("/args/edits/4", 0), 0u) << e;
  EXPECT_EQ(ok("graph.get").dump(), before.dump());

  EXPECT_EQ(error("node.remove", {{"id", "nosuch"}})["code"], "not_found");
  EXPECT_EQ(error("node.describe", {{"node", "nosuch"}})["code"], "not_found");
  EXPECT_TRUE(ok("node.describe", {{"node", "pass2"}}).is_object());
  // Leaving pass2's input dangling is invalid; the single edit's error points into the args.
  json dangling = error("edge.disconnect", {{"from", "src.out"}, {"to", "pass2.in"}, {"dry_run", true}});
  EXPECT_EQ(dangling["code"], "invalid_graph");
  EXPECT_EQ(dangling["path"].get<std::string>().rfind("/args", 0), 0u) << dangling;
  EXPECT_EQ(error("edge.connect", {{"from", "src.out"}, {"to", "nosuch.in"}})["path"], "/args/to");
  ok("tx", {{"edits", json::parse(R"([{"op": "remove_node", "id": "pass2"}])")}});
  EXPECT_FALSE(ok("graph.get")["graph"]["nodes"].contains("pass2"));
}

TEST_F(ControlServerTest, ParamsReadBackWhatWasSet) {
  ok("param.set", {{"node", "fail"}, {"param", "every"}, {"value", 7}});
  EXPECT_EQ(ok("param.get", {{"node", "fail"}, {"param", "every"}})["value"], 7);
  EXPECT_EQ(ok("param.get", {{"node", "fail"}})["params"]["every"], 7);
  EXPECT_EQ(error("param.get", {{"node", "fail"}, {"param", "nosuch"}})["path"], "/args/param");
  EXPECT_EQ(error("param.get", {{"node", "nosuch"}, {"param", "every"}})["path"], "/args/node");
  EXPECT_EQ(error("param.set", {{"node", "fail"}, {"param", "every"}, {"value", "often"}})["code"], "invalid_graph");
}

TEST_F(ControlServerTest, PathsOutsideTheRootsAreForbidden) {
  json before = ok("graph.get");
  EXPECT_EQ(error("graph.apply", {{"path", "/etc/passwd"}})["code"], "forbidden");
  EXPECT_EQ(error("graph.apply", {{"path", "../x.json"}})["path"], "/args/path");
  json e = error("tx", {{"edits", json::parse(R"([{"op": "apply", "path": "../../x.json"}])")}});
  EXPECT_EQ(e["code"], "forbidden");
  EXPECT_EQ(e["path"], "/args/edits/0/path");
  EXPECT_EQ(error("graph.apply", {{"path", "missing.json"}})["code"], "not_found");
  EXPECT_EQ(error("graph.apply", json::object())["code"], "bad_request");
  EXPECT_EQ(ok("graph.get").dump(), before.dump());
}

TEST_F(ControlServerTest, SubscriptionsFeedTheSessionQueueUntilUnsubscribed) {
  json sub = ok("events.subscribe", {{"patterns", "node.error"}, {"nodes", {"fail"}}});
  ASSERT_TRUE(wait_for_event("node.error"));
  ok("events.unsubscribe", {{"subscription", sub["subscription"]}});
  EXPECT_EQ(error("events.unsubscribe", {{"subscription", sub["subscription"]}})["code"], "not_found");
  json stats = ok("stats.get");
  EXPECT_GT(stats["waves"].get<int64_t>(), 0);
  EXPECT_EQ(stats["nodes"].size(), 4u);
  ok("stats.reset");
  json graph_sub = ok("events.subscribe", {{"patterns", {"graph.changed"}}});
  ok("param.set", {{"node", "fail"}, {"param", "every"}, {"value", 3}});
  EXPECT_TRUE(wait_for_event("graph.changed"));
  (void)graph_sub;
}

TEST_F(ControlServerTest, PauseStepResumeAndEstop) {
  EXPECT_EQ(error("engine.step")["code"], "conflict");
  EXPECT_EQ(ok("engine.pause")["paused"], true);
  EXPECT_TRUE(rt->paused());
  EXPECT_EQ(ok("engine.step", {{"waves", 3}})["stepped"], 3);
  ok("engine.resume");
  EXPECT_FALSE(rt->paused());
  EXPECT_EQ(ok("engine.estop", {{"reason", "test"}})["estopped"], true);
  EXPECT_TRUE(rt->estopped());
  EXPECT_EQ(ok("engine.estop", {{"release", true}})["estopped"], false);
}

}  // namespace
}  // namespace fovea::control
