// `fovea serve GRAPH --skills DIR --tasknets FILE` driven over its socket: the skill.* and
// agenda.* operations (tools/skill_ops.hpp, tools/agenda_ops.hpp). Each agenda op steps the
// agenda before it replies, so the states asserted here do not depend on the stepper's timing.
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
        "cam": {"type": "io.image_folder", "params": {"path": ")" << kSource << R"(/tests/data/images", "loop": true, "rate": 20}},
        "gate": {"type": "flow.gate", "params": {"open": true}}},
      "edges": [["cam.image", "gate.in"]]})";
    std::vector<std::string> args{graph.string(), "--socket", (tmp.path() / "ctl.sock").string(), "--threads", "2",
                                  "--skills", kSource + "/skills", "--tasknets", kSource + "/graphs/tasknets/orders.rap",
                                  "--tasknets", kSource + "/tests/data/sequencer/serve_agenda.rap"};
    server = std::make_unique<ServeProcess>(args, std::map<std::string, std::string>{{"XDG_RUNTIME_DIR", tmp.path().string()}});
    ASSERT_TRUE(server->started()) << server->output();
    client = std::make_unique<ControlClient>(ControlClient::connect_unix(server->unix_path()));
  }
  json ok(const std::string& op, const json& args = json::object()) {
    json r = client->request(op, args, 30'000);
    EXPECT_EQ(r["ok"], true) << op << " " << args.dump() << " → " << r.dump();
    return r["result"];
  }
  json error(const std::string& op, const json& args = json::object()) {
    json r = client->request(op, args, 30'000);
    EXPECT_EQ(r["ok"], false) << op << " " << args.dump() << " → " << r.dump();
    return r["error"];
  }
  TempDir tmp{"fovea-agenda-serve"};
  std::unique_ptr<ServeProcess> server;
  std::unique_ptr<ControlClient> client;
};

TEST_F(AgendaServe, OrderListTraceCancel) {
  json greet = ok("agenda.order", {{"entry", "(greet anna)"}});
  EXPECT_EQ(greet["entry"], "(greet anna)");
  EXPECT_EQ(greet["state"], "running");  // started by the op's own step: say done, waiting
  const int task = greet["task"];
  json follow = ok("agenda.order", {{"text", "Please follow me."}});
  EXPECT_EQ(follow["entry"], "(follow-me)");

  json list = ok("agenda.list");
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0]["task"], task);
  EXPECT_EQ(list[0]["entry"], "(greet anna)");

  json trace = ok("agenda.trace", {{"task", task}});
  ASSERT_GE(trace.size(), 2u);
  EXPECT_NE(trace[0].get<std::string>().find("pending   #1 (greet anna)"), std::string::npos) << trace.dump();
  bool said = false;
  for (const auto& line : ok("agenda.trace")) said |= line.get<std::string>().find("activate call=1 (say \"hello\")") != std::string::npos;
  EXPECT_TRUE(said);

  json halted = ok("agenda.cancel", {{"task", task}});
  EXPECT_EQ(halted["state"], "halted");  // the clean-up (say "bye") is at once
  bool bye = false;
  for (const auto& line : ok("agenda.trace")) bye |= line.get<std::string>().find("(say \"bye\")") != std::string::npos;
  EXPECT_TRUE(bye);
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
  EXPECT_EQ(error("skill.activate", {{"skill", "say"}})["code"], "not_found");  // no behaviour
  json missing = error("skill.deactivate");
  EXPECT_EQ(missing["code"], "bad_request");
  EXPECT_NE(missing["message"].get<std::string>().find("\"activation\" is required"), std::string::npos) << missing.dump();
  EXPECT_EQ(error("skill.deactivate", {{"activation", 5}})["code"], "not_found");
}

}  // namespace
}  // namespace fovea::test
