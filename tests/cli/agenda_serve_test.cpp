// `fovea serve GRAPH --skills DIR --tasknets FILE` driven over its socket: the skill.* and
// agenda.* operations (tools/skill_ops.hpp, tools/agenda_ops.hpp). Each agenda op steps the
// agenda before it replies, so the states asserted here do not depend on the stepper's timing.
#include <functional>

#include <gtest/gtest.h>

#include <fstream>

#include "engine/control_client.hpp"
#include "tests/cli/temp_dir.hpp"
#include "tests/control/serve_process.hpp"

namespace fovea::test {
namespace {

namespace fs = std::filesystem;
using control::ControlClient;

const std::string kSource = FOVEA_SOURCE_DIR;

class AgendaServe : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path graph = tmp.path() / "graph.json";
    std::ofstream(graph) << R"({"fovea": 1, "name": "agenda-serve", "nodes": {
        "cam": {"type": "io.image_folder", "params": {"path": ")"
                         << kSource << R"(/tests/data/images", "loop": true, "rate": 20}},
        "gate": {"type": "flow.gate", "params": {"open": true}},
        "speech": {"type": "hw.speech", "params": {"output": "none"}}},
      "edges": [["cam.image", "gate.in"]]})";
    std::vector<std::string> args{graph.string(),
                                  "--socket",
                                  (tmp.path() / "ctl.sock").string(),
                                  "--threads",
                                  "2",
                                  "--skills",
                                  kSource + "/skills",
                                  "--tasknets",
                                  kSource + "/graphs/tasknets/orders.rap",
                                  "--tasknets",
                                  kSource + "/tests/data/sequencer/serve_agenda.rap"};
    server = std::make_unique<ServeProcess>(
        args, std::map<std::string, std::string>{{"XDG_RUNTIME_DIR", tmp.path().string()}});
    ASSERT_TRUE(server->started()) << server->output();
    client = std::make_unique<ControlClient>(ControlClient::connect_unix(server->unix_path()));
  }
  json ok(const std::string& op, const json& args = json::object()) {
    json r = client->request(op, args, 30'000, [this](const json& e) { events.push_back(e); });
    EXPECT_EQ(r["ok"], true) << op << " " << args.dump() << " → " << r.dump();
    return r["result"];
  }
  json error(const std::string& op, const json& args = json::object()) {
    json r = client->request(op, args, 30'000, [this](const json& e) { events.push_back(e); });
    EXPECT_EQ(r["ok"], false) << op << " " << args.dump() << " → " << r.dump();
    return r["error"];
  }
  // The first event (subscribed to) that `match` accepts, from those already read or the next
  // ones; null after 30 s without it.
  json wait_event(const std::function<bool(const json&)>& match) {
    for (size_t i = 0;;) {
      for (; i < events.size(); ++i)
        if (match(events[i])) return events[i];
      auto line = client->read_line(30'000);
      if (!line) return json();
      json m = json::parse(*line);
      if (m.contains("event")) events.push_back(std::move(m));
    }
  }
  std::vector<json> events;
  TempDir tmp{"fovea-agenda-serve"};
  std::unique_ptr<ServeProcess> server;
  std::unique_ptr<ControlClient> client;
};

TEST_F(AgendaServe, OrderListTraceCancel) {
  ok("events.subscribe", {{"patterns", {"speech.said"}}, {"nodes", {"skills"}}});  // the say skill's
  json greet = ok("agenda.order", {{"entry", "(greet anna)"}});
  EXPECT_EQ(greet["entry"], "(greet anna)");
  EXPECT_EQ(greet["state"], "running");  // started by the op's own step: saying hello
  const int task = greet["task"];

  json list = ok("agenda.list");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["task"], task);
  EXPECT_EQ(list[0]["entry"], "(greet anna)");

  json trace = ok("agenda.trace", {{"task", task}});
  ASSERT_GE(trace.size(), 2u);
  EXPECT_NE(trace[0].get<std::string>().find("pending   #1 (greet anna)"), std::string::npos) << trace.dump();
  bool said = false;
  for (const auto& line : ok("agenda.trace"))
    said |= line.get<std::string>().find("activate call=1 (say \"hello\")") != std::string::npos;
  EXPECT_TRUE(said);

  // Halting runs the clean-up (say "bye"), which ends when the served graph's hw.speech has said it.
  json halting = ok("agenda.cancel", {{"task", task}});
  EXPECT_TRUE(halting["state"] == "halting" || halting["state"] == "halted") << halting.dump();
  json bye = wait_event([](const json& e) { return e["payload"]["payload"].value("text", "") == "bye"; });
  ASSERT_FALSE(bye.is_null()) << "no speech.said for the clean-up's (say \"bye\")\n"
                              << ok("agenda.trace").dump(1) << "\nevents: " << json(events).dump();
  EXPECT_EQ(bye["payload"]["skill"], "say");
  EXPECT_EQ(ok("agenda.list")[0]["state"], "halted");  // this op's step took the said event

  json follow = ok("agenda.order", {{"text", "Please follow me."}});
  EXPECT_EQ(follow["entry"], "(follow-me)");
}

// Spoken orders: the speech node hears a sentence (its `heard` parameter, the control stand-in
// for a recogniser); the agenda's next step reads it as an order, or answers aloud why not.
TEST_F(AgendaServe, SpokenOrdersBecomeEntries) {
  ok("param.set", {{"node", "speech"}, {"param", "heard"}, {"value", "search red balls"}});
  json list = ok("agenda.list");
  ASSERT_EQ(list.size(), 1u) << list.dump();
  EXPECT_EQ(list[0]["entry"], "(search-objects all ball red)");
  ok("param.set", {{"node", "speech"}, {"param", "heard"}, {"value", "dance with me"}});
  list = ok("agenda.list");
  ASSERT_EQ(list.size(), 2u) << list.dump();
  EXPECT_EQ(list[1]["entry"].get<std::string>().rfind("(say \"Sorry, I did not understand: word 1 ", 0), 0u)
      << list.dump();
}

TEST_F(AgendaServe, ErrorsSayWhatIsWrong) {
  json e = error("agenda.order", {{"text", "bring all blue cylinders from stock 1"}});
  EXPECT_EQ(e["code"], "bad_request");
  EXPECT_NE(e["message"].get<std::string>().find("to"), std::string::npos) << e.dump();
  e = error("agenda.order", {{"entry", "(no-such-rap 1)"}});
  EXPECT_EQ(e["code"], "bad_request");
  EXPECT_NE(e["message"].get<std::string>().find("no-such-rap"), std::string::npos) << e.dump();
  EXPECT_EQ(error("agenda.order", {{"text", "follow me"}, {"entry", "(follow-me)"}})["code"], "bad_request");
  EXPECT_EQ(error("agenda.cancel", {{"task", 99}})["code"], "not_found");
  EXPECT_EQ(error("agenda.cancel")["path"], "/args/task");
}

TEST_F(AgendaServe, SkillOps) {
  json skills = ok("skill.list");
  bool search = false;
  for (const auto& s : skills) search |= s["name"] == "search-object" && s["arguments"].size() == 2;
  EXPECT_TRUE(search) << skills.dump().substr(0, 300);
  EXPECT_EQ(ok("skill.active"), json::array());
  EXPECT_EQ(error("skill.activate", {{"skill", "reset-nothing"}})["code"], "not_found");
  json missing = error("skill.deactivate");
  EXPECT_EQ(missing["code"], "bad_request");
  EXPECT_NE(missing["message"].get<std::string>().find("\"activation\" is required"), std::string::npos)
      << missing.dump();
  EXPECT_EQ(error("skill.deactivate", {{"activation", 5}})["code"], "not_found");
}

}  // namespace
}  // namespace fovea::test
