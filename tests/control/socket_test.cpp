// The control socket's transport with a fake service in place of the runtime: private Unix
// socket, loopback-only TCP, the request size limit, garbage, clients that vanish, too many
// clients, and a subscriber that does not read (bounded queue, counted drops, engine never blocked).
#include <unistd.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>

#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <thread>

#include "engine/control_client.hpp"
#include "engine/control_socket.hpp"
#include "tests/cli/temp_dir.hpp"

namespace fovea::control {
namespace {

namespace fs = std::filesystem;

// Replies ok to every request; "emit" {"n"} pushes n events into the session's queue, as the
// EventBus handler of a subscription would; "whoami" tells whether the session needs a token.
class FakeService final : public LineService {
 public:
  std::unique_ptr<Session> open_session(std::string peer, bool needs_token, std::function<void()> wake) override {
    auto s = std::make_unique<Session>();
    s->peer = std::move(peer);
    s->needs_token = needs_token;
    s->events = std::make_shared<EventQueue>(queue_capacity, std::move(wake));
    std::lock_guard lock(mu);
    last_queue = s->events;
    ++opened;
    cv.notify_all();
    return s;
  }
  std::string handle_line(std::string_view line, Session& s) override {
    ParseResult p = parse_request(line);
    if (!p.request) return encode_line(error_reply(p.id, *p.error));
    const Request& r = *p.request;
    if (r.op == "emit") {
      int n = r.args.value("n", 1);
      for (int i = 0; i < n; ++i) {
        Event e;
        e.name = "tick";
        e.seq = i;
        s.events->push(e);
      }
    }
    return encode_line(ok_reply(r.id, {{"op", r.op}, {"needs_token", s.needs_token}}));
  }
  void close_session(Session& s) override {
    s.events->close();
    std::lock_guard lock(mu);
    ++closed;
    cv.notify_all();
  }
  bool wait_closed(int n) {
    std::unique_lock lock(mu);
    return cv.wait_for(lock, std::chrono::seconds(10), [&] { return closed >= n; });
  }
  bool wait_opened(int n) {
    std::unique_lock lock(mu);
    return cv.wait_for(lock, std::chrono::seconds(10), [&] { return opened >= n; });
  }

  size_t queue_capacity = kDefaultEventQueue;
  std::mutex mu;
  std::condition_variable cv;
  int opened = 0, closed = 0;
  std::shared_ptr<EventQueue> last_queue;
};

class ControlSocketTest : public ::testing::Test {
 protected:
  void SetUp() override { setenv("XDG_RUNTIME_DIR", tmp.path().c_str(), 1); }
  void TearDown() override {
    stop();
    unsetenv("XDG_RUNTIME_DIR");
  }
  void start(SocketOptions o = {}) {
    socket = std::make_unique<ControlSocket>(service, o);
    path = socket->listen_unix();
  }
  void serve() {
    thread = std::thread([this] { socket->run(); });
  }
  void stop() {
    if (thread.joinable()) {
      socket->stop();
      thread.join();
    }
    socket.reset();
  }
  ControlClient connect() { return ControlClient::connect_unix(path); }
  static json reply(ControlClient& c) {
    auto line = c.read_line(10'000);
    EXPECT_TRUE(line) << "no reply";
    return line ? json::parse(*line) : json();
  }

  test::TempDir tmp{"fovea-sock"};
  FakeService service;
  std::unique_ptr<ControlSocket> socket;
  std::thread thread;
  fs::path path;
};

TEST_F(ControlSocketTest, DefaultSocketIsPrivateAndRemovedAtTheEnd) {
  start();
  fs::path dir = path.parent_path();
  EXPECT_EQ(dir, tmp.path() / ("fovea-" + std::to_string(getpid())));
  struct stat st {};
  ASSERT_EQ(stat(dir.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  ASSERT_EQ(lstat(path.c_str(), &st), 0);
  EXPECT_TRUE(S_ISSOCK(st.st_mode));
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  socket.reset();
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(dir));
}

TEST_F(ControlSocketTest, ExplicitPathReplacesAStaleSocketAndRefusesALiveOne) {
  fs::path p = tmp.path() / "run" / "ctl.sock";
  {
    ControlSocket first(service);
    EXPECT_EQ(first.listen_unix(p), p);
    struct stat st {};
    ASSERT_EQ(stat(p.parent_path().c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0700u);  // the missing parent was made private
    ControlSocket second(service);
    EXPECT_THROW(second.listen_unix(p), std::runtime_error);  // someone listens there
  }
  fs::create_directories(p.parent_path());  // the first server removed the directory it made
  {
    // A stale socket file, as a server that crashed leaves it: bound, closed, never unlinked.
    int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", p.c_str());
    ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);  // NOLINT
    close(fd);
    ASSERT_TRUE(fs::exists(p));
    ControlSocket a(service);
    EXPECT_EQ(a.listen_unix(p), p);
    ControlClient c = ControlClient::connect_unix(p);  // the new one listens
  }
  std::ofstream(tmp.path() / "plain") << "x";
  ControlSocket c(service);
  EXPECT_THROW(c.listen_unix(tmp.path() / "plain"), std::runtime_error);
}

TEST_F(ControlSocketTest, OverlongLinesGetTooLargeAndTheConnectionSurvives) {
  SocketOptions o;
  o.max_request = 1 << 20;
  start(o);
  serve();
  ControlClient c = connect();
  std::string big = R"({"id": 1, "op": "hello", "args": {"pad": ")" + std::string(2 << 20, 'x') + "\"}}\n";
  c.send_raw(big);
  json r = reply(c);
  EXPECT_EQ(r["error"]["code"], "too_large");
  EXPECT_TRUE(r["id"].is_null());
  EXPECT_EQ(c.request("hello")["ok"], true);
}

TEST_F(ControlSocketTest, GarbageOnOneConnectionHarmsNoOther) {
  start();
  serve();
  ControlClient good = connect(), bad = connect();
  bad.send_raw(std::string("\x00\x01\xfe\xff garbage\n", 14));
  EXPECT_EQ(reply(bad)["error"]["code"], "parse_error");
  bad.send_raw("{\"id\": 9, \"op\": \n");
  EXPECT_EQ(reply(bad)["error"]["code"], "parse_error");
  bad.send_raw("\n   \n");  // blank lines are not requests: no reply
  EXPECT_EQ(good.request("stats.get")["ok"], true);
  EXPECT_EQ(bad.request("hello")["ok"], true);
}

TEST_F(ControlSocketTest, AClientVanishingMidRequestIsCleanedUp) {
  start();
  serve();
  {
    ControlClient c = connect();
    c.send_raw(R"({"id": 1, "op": "hel)");
  }  // closed with half a request sent
  ASSERT_TRUE(service.wait_closed(1));
  {
    ControlClient c = connect();
    c.send_raw(R"({"id": 2, "op": "emit", "args": {"n": 100}})"
               "\n"
               R"({"id": 3, "op": "emit"})"
               "\n");
  }  // gone before reading the replies and events
  ASSERT_TRUE(service.wait_closed(2));
  ControlClient c = connect();
  EXPECT_EQ(c.request("hello")["ok"], true);
}

TEST_F(ControlSocketTest, TooManyClientsAreTurnedAwayWithAnError) {
  SocketOptions o;
  o.max_clients = 2;
  start(o);
  serve();
  ControlClient a = connect(), b = connect();
  ASSERT_EQ(a.request("hello")["ok"], true);
  ASSERT_EQ(b.request("hello")["ok"], true);
  ControlClient c = connect();
  json r = reply(c);
  EXPECT_EQ(r["error"]["code"], "conflict");
  EXPECT_FALSE(c.read_line(10'000));
  EXPECT_TRUE(c.eof());
}

TEST_F(ControlSocketTest, ASlowSubscriberDropsTheOldestEventsAndIsToldHowMany) {
  service.queue_capacity = 100;
  start();
  serve();
  ControlClient c = connect();
  c.send_line(R"({"id": "emit", "op": "emit", "args": {"n": 1000}})");
  int events = 0;
  int64_t dropped = 0;
  json r = c.request("hello", json::object(), 10'000, [&](const json& e) {
    if (e["event"] == "events.dropped") dropped += e["payload"]["dropped"].get<int64_t>();
    else ++events;
  });
  EXPECT_EQ(r["ok"], true);
  EXPECT_EQ(dropped, 900);
  EXPECT_EQ(events, 100);
}

TEST_F(ControlSocketTest, PublishingNeverWaitsForAClientThatDoesNotRead) {
  service.queue_capacity = 64;
  SocketOptions o;
  o.max_output = 4096;  // the socket stops draining this client's queue almost at once
  start(o);
  serve();
  ControlClient c = connect();
  ASSERT_EQ(c.request("hello")["ok"], true);
  std::shared_ptr<EventQueue> q;
  {
    std::lock_guard lock(service.mu);
    q = service.last_queue;
  }
  // An engine thread publishing far more than the client reads: every push returns.
  std::thread engine([&] {
    Event e;
    e.name = "tick";
    e.payload = {{"pad", std::string(200, 'p')}};
    for (int i = 0; i < 50'000; ++i) q->push(e);
  });
  engine.join();
  EXPECT_GT(q->dropped_total(), 40'000);
  // The client is still served afterwards (its backlog of events arrives first).
  int events = 0;
  json r = c.request("hello", json::object(), 10'000, [&](const json&) { ++events; });
  EXPECT_EQ(r["ok"], true);
  EXPECT_GT(events, 0);
}

TEST_F(ControlSocketTest, TcpListensOnLoopbackOnlyAndItsSessionsNeedTheToken) {
  for (const char* bad : {"0.0.0.0:7700", "192.168.1.20:7700", "[::]:7700", "example.com:7700", "127.0.0.1",
                          "127.0.0.1:99999", "127.0.0.1:port"})
    EXPECT_THROW(parse_tcp_endpoint(bad), std::invalid_argument) << bad;
  EXPECT_EQ(parse_tcp_endpoint("localhost:0").host, "127.0.0.1");
  EXPECT_EQ(parse_tcp_endpoint("[::1]:7700").port, 7700);
  EXPECT_EQ(parse_tcp_endpoint("127.8.9.10:1").host, "127.8.9.10");
  start();
  EXPECT_THROW(socket->listen_tcp("0.0.0.0:0"), std::invalid_argument);
  std::string bound = socket->listen_tcp("127.0.0.1:0");
  ASSERT_EQ(bound.rfind("127.0.0.1:", 0), 0u);
  EXPECT_NE(bound, "127.0.0.1:0");
  serve();
  ControlClient tcp = ControlClient::connect_tcp(bound);
  EXPECT_EQ(tcp.request("whoami")["result"]["needs_token"], true);
  ControlClient local = connect();
  EXPECT_EQ(local.request("whoami")["result"]["needs_token"], false);
}

}  // namespace
}  // namespace fovea::control
