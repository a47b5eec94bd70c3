// A real `fovea serve` process driven over its socket (issue 3, done-when 4 and 5): it loads,
// rewires, subscribes and receives events; survives more than a thousand malformed requests on
// one connection while another is served; refuses non-loopback TCP, wrong tokens and paths outside
// the allowed directories; and `fovea ctl` works against it in all three modes.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "engine/control_client.hpp"
#include "tests/cli/temp_dir.hpp"
#include "tests/control/serve_process.hpp"

namespace fovea::test {
namespace {

namespace fs = std::filesystem;
using control::ControlClient;

std::string images_dir() { return std::string(FOVEA_SOURCE_DIR) + "/tests/data/images"; }

// cam → gray → gate → log; the camera loops at a modest rate so waves keep flowing.
json served_graph() {
  return json::parse(R"({
    "fovea": 1,
    "name": "serve-test",
    "nodes": {
      "cam":  {"type": "io.image_folder", "params": {"path": ")" +
                     images_dir() + R"(", "loop": true, "rate": 100}},
      "gray": {"type": "color.convert", "params": {"to": "gray"}},
      "gate": {"type": "flow.gate", "params": {"open": true}},
      "log":  {"type": "io.jsonl_sink", "params": {"path": "out/packets.jsonl", "events": []}}
    },
    "edges": [["cam.image", "gray.image"], ["gray.image", "gate.in"], ["gate.out", "log.in"]]
  })");
}

void write_json(const fs::path& p, const json& j) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << j.dump(2) << "\n";
}

class ServeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    graph_file = tmp.path() / "served" / "graph.json";
    write_json(graph_file, served_graph());
    socket_path = (tmp.path() / "run" / "ctl.sock").string();
  }
  std::unique_ptr<ServeProcess> serve(std::vector<std::string> extra = {}) {
    std::vector<std::string> args{graph_file.string(), "--socket", socket_path, "--threads", "2"};
    args.insert(args.end(), extra.begin(), extra.end());
    auto p = std::make_unique<ServeProcess>(
        args, std::map<std::string, std::string>{{"XDG_RUNTIME_DIR", tmp.path().string()}});
    EXPECT_TRUE(p->started()) << p->output();
    return p;
  }
  static json ok(ControlClient& c, const std::string& op, const json& args = json::object()) {
    json r = c.request(op, args, 30'000);
    EXPECT_EQ(r["ok"], true) << op << " " << args.dump() << " → " << r.dump();
    return r["result"];
  }
  static std::string error_code(ControlClient& c, const std::string& op, const json& args = json::object()) {
    json r = c.request(op, args, 30'000);
    EXPECT_EQ(r["ok"], false) << op << " " << args.dump() << " → " << r.dump();
    return r.contains("error") ? r["error"].value("code", std::string()) : std::string();
  }
  // Reads pushed events until one named `name` arrives (other lines are kept for later).
  static json wait_event(ControlClient& c, const std::string& name) {
    for (;;) {
      auto line = c.read_line(30'000);
      if (!line) return json();
      json m = json::parse(*line);
      if (m.contains("event") && m["event"] == name) return m;
    }
  }

  TempDir tmp{"fovea-serve"};
  fs::path graph_file;
  std::string socket_path;
};

TEST_F(ServeTest, LoadsRewiresSubscribesAndStopsCleanly) {
  auto server = serve({"--allow-dir", std::string(FOVEA_SOURCE_DIR) + "/tests/data"});
  ControlClient c = ControlClient::connect_unix(server->unix_path());
  json hello = ok(c, "hello");
  EXPECT_EQ(hello["protocol"], 1);
  EXPECT_EQ(hello["engine"], FOVEA_VERSION);
  EXPECT_EQ(hello["graph_format"], 1);
  EXPECT_GE(hello["ops"].size(), 21u);

  json types = ok(c, "types.list");
  bool has_gate = false;
  for (const auto& t : types["types"]) has_gate |= t.value("type", t.value("name", "")) == "flow.gate";
  EXPECT_TRUE(has_gate) << types.dump().substr(0, 400);
  EXPECT_EQ(error_code(c, "types.list", {{"type", "no.such"}}), "not_found");

  json g = ok(c, "graph.get");
  EXPECT_EQ(g["graph"]["nodes"].size(), 4u);
  uint64_t epoch = g["epoch"];

  json sub = ok(c, "events.subscribe", {{"patterns", {"graph.*", "engine.*"}}});
  EXPECT_TRUE(sub["subscription"].is_number());

  // A single-edit op is a one-edit transaction: a new epoch and a graph.changed event.
  json set = ok(c, "param.set", {{"node", "gate"}, {"param", "open"}, {"value", false}});
  EXPECT_GT(set["epoch"].get<uint64_t>(), epoch);
  json changed = wait_event(c, "graph.changed");
  ASSERT_FALSE(changed.is_null());
  EXPECT_EQ(changed["epoch"], set["epoch"]);
  EXPECT_EQ(ok(c, "param.get", {{"node", "gate"}, {"param", "open"}})["value"], false);
  EXPECT_EQ(ok(c, "param.get", {{"node", "gray"}})["params"]["to"], "gray");

  // Several edits at once, all or nothing.
  json tx = ok(c, "tx", {{"edits", json::parse(R"([
      {"op": "add_node", "id": "open", "type": "morph.filter", "params": {"op": "open", "size": 3}},
      {"op": "connect", "from": "gray.image", "to": "open.image"},
      {"op": "connect", "from": "open.image", "to": "log.in2"}])")}});
  EXPECT_EQ(tx["ok"], true);
  json before = ok(c, "graph.get");
  EXPECT_TRUE(before["graph"]["nodes"].contains("open"));

  // A transaction whose last edit is invalid changes nothing; so does a dry run.
  std::string code = error_code(c, "tx", {{"edits", json::parse(R"([
      {"op": "set_param", "node": "open", "param": "size", "value": 5},
      {"op": "connect", "from": "open.image", "to": "nosuch.in"}])")}});
  EXPECT_TRUE(code == "invalid_graph" || code == "not_found") << code;
  json dry = ok(c, "node.remove", {{"id", "open"}, {"dry_run", true}});
  EXPECT_EQ(dry["dry_run"], true);
  EXPECT_EQ(ok(c, "graph.get").dump(), before.dump());

  EXPECT_TRUE(ok(c, "node.describe", {{"node", "open"}}).is_object());
  EXPECT_EQ(error_code(c, "node.describe", {{"node", "nosuch"}}), "not_found");
  EXPECT_EQ(error_code(c, "param.get", {{"node", "gray"}, {"param", "nosuch"}}), "not_found");
  EXPECT_TRUE(ok(c, "stats.get")["nodes"].is_array());
  ok(c, "stats.reset");
  ok(c, "engine.pause");
  EXPECT_EQ(ok(c, "engine.step", {{"waves", 2}})["stepped"], 2);
  ok(c, "engine.resume");
  EXPECT_EQ(error_code(c, "engine.step"), "conflict");  // not paused

  ok(c, "edge.disconnect", {{"from", "open.image"}, {"to", "log.in2"}});
  ok(c, "node.remove", {{"id", "open"}});
  ok(c, "edge.connect", {{"from", "gray.image"}, {"to", "log.in2"}});
  // A node with a trigger input must come with its edge (a tx); a source may come alone.
  EXPECT_EQ(error_code(c, "node.add", {{"id", "gray2"}, {"type", "color.convert"}}), "invalid_graph");
  ok(c, "node.add", {{"id", "cam2"}, {"type", "io.image_folder"}, {"params", {{"path", images_dir()}}}});
  ok(c, "node.lifecycle", {{"node", "cam2"}, {"state", "inactive"}});

  // A whole desired graph from a file next to the served one: cam2 and the new edge go.
  fs::path behaviour = graph_file.parent_path() / "behaviours" / "plain.json";
  write_json(behaviour, served_graph());
  json applied = ok(c, "graph.apply", {{"path", "behaviours/plain.json"}});
  EXPECT_EQ(applied["ok"], true);
  json plain = ok(c, "graph.get")["graph"];
  EXPECT_FALSE(plain["nodes"].contains("cam2"));
  EXPECT_EQ(plain["edges"].size(), 3u);
  json inline_graph = served_graph();
  inline_graph["nodes"]["gate"]["params"]["open"] = true;
  ok(c, "graph.apply", {{"graph", inline_graph}, {"dry_run", true}});

  json estop = ok(c, "engine.estop", {{"reason", "test"}});
  EXPECT_EQ(estop["estopped"], true);
  EXPECT_FALSE(wait_event(c, "engine.estop").is_null());
  EXPECT_EQ(ok(c, "engine.estop", {{"release", true}})["estopped"], false);
  ok(c, "events.unsubscribe", {{"subscription", sub["subscription"]}});
  EXPECT_EQ(error_code(c, "events.unsubscribe", {{"subscription", sub["subscription"]}}), "not_found");

  EXPECT_EQ(server->terminate(), 0) << server->output();
  EXPECT_FALSE(fs::exists(socket_path));
}

// Requests that must each get an error reply, from a fixed seed.
std::vector<std::string> malformed_requests(int n) {
  std::mt19937 rng(20261214);
  const std::vector<std::string> valid = {
      R"({"id": 1, "op": "param.set", "args": {"node": "gate", "param": "open", "value": true}})",
      R"({"id": "x", "op": "tx", "args": {"edits": [{"op": "remove_node", "id": "gray"}]}})",
      R"({"id": 3, "op": "events.subscribe", "args": {"patterns": ["object.*"]}})", R"({"id": 4, "op": "hello"})"};
  const std::vector<std::string> wrong_types = {
      R"({"id": 10, "op": "param.set", "args": {"node": 5, "param": "open", "value": true}})",
      R"({"id": 11, "op": "param.set", "args": {"node": "gate", "param": "open", "value": "wide"}})",
      R"({"id": 12, "op": "engine.step", "args": {"waves": "many"}})",
      R"({"id": 13, "op": "tx", "args": {"edits": "all of them"}})",
      R"({"id": 14, "op": "tx", "args": {"edits": [{"op": "explode"}]}})",
      R"({"id": 15, "op": "events.subscribe", "args": {"patterns": [1, 2]}})",
      R"({"id": 16, "op": "param.get", "args": "gate"})",
      R"({"id": [16], "op": "hello"})",
      R"({"id": 17, "op": 42})",
      R"({"id": 18, "op": "node.add", "args": {"id": "n", "type": "no.such.type"}})",
      R"({"id": 19, "op": "edge.connect", "args": {"from": "gray", "to": "log.in"}})",
      R"({"id": 20, "op": "graph.apply", "args": {"graph": [], "path": "x.json"}})",
      R"({"id": 21, "op": "hello", "args": {"dryrun": true}})",
      R"([1, 2, 3])",
      R"("just a string")",
      R"({"id": 22, "op": "engine.step", "args": {"waves": 1, "waves": 2}})"};
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) {
    switch (i % 4) {
      case 0: {  // truncated JSON
        const std::string& v = valid[i / 4 % valid.size()];
        size_t cut = 1 + rng() % (v.size() - 2);
        out.push_back(v.substr(0, cut));
        break;
      }
      case 1: out.push_back(wrong_types[i / 4 % wrong_types.size()]); break;
      case 2:
        out.push_back(R"({"id": )" + std::to_string(i) + R"(, "op": "no.such.op)" + std::to_string(i) + "\"}");
        break;
      default: {  // random bytes: no newline, not blank
        std::string s(1 + rng() % 200, '\0');
        for (char& ch : s) {
          ch = static_cast<char>(rng() % 256);
          if (ch == '\n') ch = '\x01';
        }
        s[0] = '\x02';
        out.push_back(s);
      }
    }
  }
  return out;
}

TEST_F(ServeTest, EveryMalformedRequestGetsAnErrorAndTheServerGoesOn) {
  auto server = serve();
  ControlClient other = ControlClient::connect_unix(server->unix_path());
  ControlClient c = ControlClient::connect_unix(server->unix_path());
  ok(c, "events.subscribe", {{"patterns", "graph.*"}});

  std::vector<std::string> bad = malformed_requests(1200);
  bad.insert(bad.begin() + 600,
             "{\"id\": 1, \"op\": \"hello\", \"args\": {\"pad\": \"" + std::string(2 << 20, 'x') + "\"}}");
  const std::set<std::string> codes = {"parse_error", "bad_request", "unknown_op", "not_found",    "invalid_graph",
                                       "conflict",    "forbidden",   "too_large",  "unauthorized", "internal"};
  size_t replies = 0, too_large = 0;
  // Pipelined in batches: the server reads, replies and reads on while we read.
  for (size_t start = 0; start < bad.size(); start += 100) {
    size_t end = std::min(bad.size(), start + 100);
    std::string batch;
    for (size_t i = start; i < end; ++i) batch += bad[i] + "\n";
    c.send_raw(batch);
    for (size_t i = start; i < end;) {
      auto line = c.read_line(30'000);
      ASSERT_TRUE(line) << "no reply to request " << i << ": " << bad[i].substr(0, 80);
      json m = json::parse(*line);
      if (m.contains("event")) continue;
      ASSERT_EQ(m["ok"], false) << "request " << i << " " << bad[i].substr(0, 80) << " → " << *line;
      std::string code = m["error"]["code"];
      EXPECT_TRUE(codes.count(code)) << code;
      too_large += code == "too_large";
      ++replies;
      ++i;
    }
    // The other connection is served all along.
    if (start % 400 == 0) ok(other, "param.get", {{"node", "gray"}, {"param", "to"}});
  }
  EXPECT_EQ(replies, bad.size());
  EXPECT_EQ(too_large, 1u);
  EXPECT_EQ(ok(c, "hello")["protocol"], 1);
  EXPECT_EQ(ok(other, "hello")["protocol"], 1);
  // A client that vanishes with half a request written does not disturb the server.
  {
    ControlClient gone = ControlClient::connect_unix(server->unix_path());
    gone.send_raw(R"({"id": 1, "op": "param.s)");
  }
  ControlClient after = ControlClient::connect_unix(server->unix_path());
  EXPECT_EQ(ok(after, "hello")["protocol"], 1);
  EXPECT_EQ(server->terminate(), 0) << server->output();
}

TEST_F(ServeTest, DefaultSocketLivesInAPrivateDirectory) {
  auto p = std::make_unique<ServeProcess>(std::vector<std::string>{graph_file.string(), "--threads", "1"},
                                          std::map<std::string, std::string>{{"XDG_RUNTIME_DIR", tmp.path().string()}});
  ASSERT_TRUE(p->started()) << p->output();
  fs::path sock = p->unix_path();
  EXPECT_EQ(sock.parent_path().parent_path(), tmp.path());
  EXPECT_EQ(sock.parent_path().filename().string().rfind("fovea-", 0), 0u);
  struct stat st {};
  ASSERT_EQ(stat(sock.parent_path().c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  ASSERT_EQ(lstat(sock.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(p->terminate(), 0) << p->output();
  EXPECT_FALSE(fs::exists(sock.parent_path()));
}

TEST_F(ServeTest, TcpIsLoopbackOnlyAndNeedsTheToken) {
  fs::path token = tmp.path() / "token";
  std::ofstream(token) << "s3cret-token\n";
  fs::permissions(token, fs::perms::owner_read | fs::perms::owner_write);
  for (const char* addr : {"0.0.0.0:0", "192.0.2.1:7700", "[::]:0"}) {
    ProcessResult r = run_fovea(
        {"serve", graph_file.string(), "--socket", socket_path, "--tcp", addr, "--token-file", token.string()});
    EXPECT_EQ(r.exit_code, 2) << addr << ": " << r.out;
    EXPECT_NE(r.out.find("loopback"), std::string::npos) << r.out;
  }
  ProcessResult no_token = run_fovea({"serve", graph_file.string(), "--socket", socket_path, "--tcp", "127.0.0.1:0"});
  EXPECT_EQ(no_token.exit_code, 2) << no_token.out;

  auto server = serve({"--tcp", "127.0.0.1:0", "--token-file", token.string()});
  ASSERT_FALSE(server->tcp().empty()) << server->output();
  ControlClient c = ControlClient::connect_tcp(server->tcp());
  EXPECT_EQ(error_code(c, "graph.get"), "unauthorized");
  EXPECT_EQ(error_code(c, "hello"), "unauthorized");
  EXPECT_EQ(error_code(c, "hello", {{"token", "s3cret-tokem"}}), "unauthorized");
  EXPECT_EQ(error_code(c, "hello", {{"token", "s3cret"}}), "unauthorized");
  EXPECT_EQ(error_code(c, "stats.get"), "unauthorized");
  ok(c, "hello", {{"token", "s3cret-token"}});
  EXPECT_EQ(ok(c, "graph.get")["graph"]["nodes"].size(), 4u);
  ok(c, "hello");                                                           // a second hello keeps the session
  EXPECT_EQ(error_code(c, "hello", {{"token", "guess"}}), "unauthorized");  // a wrong one ends it
  EXPECT_EQ(error_code(c, "graph.get"), "unauthorized");
  // fovea ctl says hello with the token itself.
  ProcessResult ctl = run_fovea(
      {"ctl", "--tcp", server->tcp(), "--token-file", token.string(), "param.get", "gray", "to"}, Streams::separate);
  EXPECT_EQ(ctl.exit_code, 0) << ctl.err;
  EXPECT_EQ(json::parse(ctl.out)["value"], "gray");
  // The Unix socket needs no token: its file mode already says who may connect.
  ControlClient local = ControlClient::connect_unix(server->unix_path());
  ok(local, "graph.get");
  EXPECT_EQ(server->terminate(), 0) << server->output();
}

TEST_F(ServeTest, PathsOutsideTheAllowedDirectoriesAreForbidden) {
  fs::path outside = tmp.path() / "elsewhere" / "graph.json";
  write_json(outside, served_graph());
  auto server = serve();
  ControlClient c = ControlClient::connect_unix(server->unix_path());
  json before = ok(c, "graph.get");
  EXPECT_EQ(error_code(c, "graph.apply", {{"path", outside.string()}}), "forbidden");
  EXPECT_EQ(error_code(c, "graph.apply", {{"path", "../elsewhere/graph.json"}}), "forbidden");
  EXPECT_EQ(error_code(c, "graph.apply", {{"path", "/etc/passwd"}, {"dry_run", true}}), "forbidden");
  EXPECT_EQ(error_code(c, "tx", {{"edits", {{{"op", "apply"}, {"path", "../elsewhere/graph.json"}}}}}), "forbidden");
  fs::create_symlink(tmp.path() / "elsewhere", graph_file.parent_path() / "link");
  EXPECT_EQ(error_code(c, "graph.apply", {{"path", "link/graph.json"}}), "forbidden");
  // A path parameter of a new node is checked by the transaction against the same roots.
  EXPECT_EQ(error_code(c, "node.add", {{"id", "cam2"}, {"type", "io.image_folder"}, {"params", {{"path", "/"}}}}),
            "forbidden");
  EXPECT_EQ(ok(c, "graph.get").dump(), before.dump());
  EXPECT_EQ(server->terminate(), 0) << server->output();

  // With --allow-dir the same file may be applied.
  auto allowed = serve({"--allow-dir", (tmp.path() / "elsewhere").string(), "--allow-dir",
                        std::string(FOVEA_SOURCE_DIR) + "/tests/data"});
  ControlClient d = ControlClient::connect_unix(allowed->unix_path());
  ok(d, "graph.apply", {{"path", outside.string()}, {"dry_run", true}});
  EXPECT_EQ(allowed->terminate(), 0) << allowed->output();
}

TEST_F(ServeTest, CtlOneShotScriptAndWatch) {
  auto server = serve();
  std::string sock = server->unix_path();
  ProcessResult get = run_fovea({"ctl", "--socket", sock, "param.get", "gray", "to"}, Streams::separate);
  EXPECT_EQ(get.exit_code, 0) << get.err;
  EXPECT_EQ(json::parse(get.out)["value"], "gray");
  ProcessResult set = run_fovea({"ctl", "--socket", sock, "param.set", "gate", "open", "false"}, Streams::separate);
  EXPECT_EQ(set.exit_code, 0) << set.err;
  EXPECT_EQ(json::parse(set.out)["ok"], true);
  ProcessResult dry = run_fovea({"ctl", "--socket", sock, "--dry-run", "node.remove", "log"}, Streams::separate);
  EXPECT_EQ(dry.exit_code, 0) << dry.err;
  EXPECT_EQ(json::parse(dry.out)["dry_run"], true);
  ProcessResult refused = run_fovea({"ctl", "--socket", sock, "param.get", "nosuch", "x"}, Streams::separate);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("not_found"), std::string::npos) << refused.err;
  ProcessResult usage = run_fovea({"ctl", "--socket", sock, "param.set", "gate"}, Streams::separate);
  EXPECT_EQ(usage.exit_code, 2);
  ProcessResult unreachable =
      run_fovea({"ctl", "--socket", (tmp.path() / "none.sock").string(), "hello"}, Streams::separate);
  EXPECT_EQ(unreachable.exit_code, 1);
  ProcessResult raw = run_fovea({"ctl", "--socket", sock, "--json", R"({"node": "gray", "param": "to"})", "param.get"},
                                Streams::separate);
  EXPECT_EQ(raw.exit_code, 0) << raw.err;

  // Script mode: one reply line per request line, in order; an error makes the exit code 2.
  ProcessResult script = run_fovea_with_stdin({"ctl", "--socket", sock, "-"},
                                              "{\"id\": 1, \"op\": \"hello\"}\n\n{\"id\": 2, \"op\": \"param.get\", "
                                              "\"args\": {\"node\": \"gate\", \"param\": \"open\"}}\n"
                                              "not json\n{\"id\": 3, \"op\": \"param.set\", \"args\": {\"node\": "
                                              "\"gate\", \"param\": \"open\", \"value\": true}}\n");
  EXPECT_EQ(script.exit_code, 2) << script.err;
  std::vector<json> lines;
  std::istringstream in(script.out);
  for (std::string l; std::getline(in, l);) lines.push_back(json::parse(l));
  ASSERT_EQ(lines.size(), 4u) << script.out;
  EXPECT_EQ(lines[0]["id"], 1);
  EXPECT_EQ(lines[1]["result"]["value"], false);
  EXPECT_EQ(lines[2]["error"]["code"], "parse_error");
  EXPECT_EQ(lines[3]["ok"], true);

  // watch: prints the events as JSON lines; --count ends it. The rewire happens once it
  // subscribed, which its stderr says; a second client triggers it.
  int out[2], err[2];
  ASSERT_EQ(pipe2(out, O_CLOEXEC), 0);
  ASSERT_EQ(pipe2(err, O_CLOEXEC), 0);
  int devnull = open("/dev/null", O_RDONLY | O_CLOEXEC);
  pid_t watcher = spawn({fovea_bin(), "ctl", "--socket", sock, "watch", "graph.*", "--count", "1"},
                        environment_with({}), devnull, out[1], err[1]);
  close(out[1]);
  close(err[1]);
  close(devnull);
  std::string err_text;
  while (err_text.find("watching") == std::string::npos) {
    pollfd p{err[0], POLLIN, 0};
    ASSERT_GT(poll(&p, 1, 30'000), 0) << "watch did not subscribe";
    char buf[512];
    ssize_t n = read(err[0], buf, sizeof buf);
    ASSERT_GT(n, 0) << err_text;
    err_text.append(buf, static_cast<size_t>(n));
  }
  ControlClient c = ControlClient::connect_unix(sock);
  ok(c, "param.set", {{"node", "gate"}, {"param", "open"}, {"value", false}});
  std::string watched;
  for (;;) {
    pollfd p{out[0], POLLIN, 0};
    ASSERT_GT(poll(&p, 1, 30'000), 0) << "no event from watch";
    char buf[4096];
    ssize_t n = read(out[0], buf, sizeof buf);
    if (n <= 0) break;
    watched.append(buf, static_cast<size_t>(n));
  }
  close(out[0]);
  close(err[0]);
  EXPECT_EQ(wait_exit(watcher), 0);
  json ev = json::parse(watched.substr(0, watched.find('\n')));
  EXPECT_EQ(ev["event"], "graph.changed");
  EXPECT_EQ(server->terminate(), 0) << server->output();
}

}  // namespace
}  // namespace fovea::test
