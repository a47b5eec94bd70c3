// Runtime behaviour (DESIGN §5): ordering, determinism, parallelism, drops, failures.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "tests/support/graph_fixture.hpp"

namespace fovea::testing {
namespace {

class RuntimeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Collector::get().reset();
    Rendezvous::get().reset();
  }
};

TEST_F(RuntimeTest, FileSourceChainDeliversEveryFrameInOrder) {
  auto g = graph_from(R"({"fovea": 1, "nodes": {
      "src": {"type": "test.counter", "params": {"count": 200}},
      "p1": {"type": "test.pass"}, "p2": {"type": "test.pass"},
      "sink": {"type": "test.collect"}},
    "edges": [["src.out", "p1.in"], ["p1.out", "p2.in"], ["p2.out", "sink.in"]]})");
  RunOptions opt;
  opt.threads = 2;
  opt.max_in_flight = 4;
  Runtime rt(test_registry(), g, opt);
  rt.run();
  auto seqs = Collector::get().seqs("sink");
  ASSERT_EQ(seqs.size(), 200u);
  for (size_t i = 0; i < seqs.size(); ++i) EXPECT_EQ(seqs[i], static_cast<int64_t>(i));
  EXPECT_EQ(rt.drops(), 0);
  EXPECT_EQ(rt.waves_completed(), 200);
}

TEST_F(RuntimeTest, FanOutSharesOnePacket) {
  auto g = graph_from(R"({"fovea": 1, "nodes": {
      "src": {"type": "test.counter", "params": {"count": 3}},
      "a": {"type": "test.collect"}, "b": {"type": "test.collect"}},
    "edges": [["src.out", "a.in"], ["src.out", "b.in"]]})");
  Runtime rt(test_registry(), g, {});
  rt.run();
  auto a = Collector::get().packets("a"), b = Collector::get().packets("b");
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(a[i].data(), b[i].data()) << "fan-out must share, not copy";
}

TEST_F(RuntimeTest, OutputsCarryTheWaveMetadataAndProducer) {
  auto g = graph_from(R"({"fovea": 1, "nodes": {
      "src": {"type": "test.counter", "params": {"count": 2, "rate": 10}},
      "sink": {"type": "test.collect"}},
    "edges": [["src.out", "sink.in"]]})");
  RunOptions opt;
  opt.deterministic = true;
  opt.epoch = 7;
  Runtime rt(test_registry(), g, opt);
  rt.run();
  auto p = Collector::get().packets("sink");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[1].meta().source, "src");
  EXPECT_EQ(p[1].meta().seq, 1);
  EXPECT_DOUBLE_EQ(p[1].meta().stamp, 0.1);
  EXPECT_EQ(p[1].meta().epoch, 7u);
  ASSERT_NE(p[1].origin(), nullptr);
  EXPECT_EQ(p[1].origin()->node, "src");
  EXPECT_EQ(p[1].origin()->port, "out");
}

// Two sources, parallel branches, a latest input fed by the other source: the JSON lines must be
// byte-identical at any thread count in deterministic mode (issue #2, done-when 3).
std::string run_two_source_graph(int threads, const std::filesystem::path& out) {
  std::ostringstream text;
  text << R"({"fovea": 1, "nodes": {
      "fast": {"type": "test.counter", "params": {"count": 60, "rate": 30}},
      "slow": {"type": "test.counter", "params": {"count": 25, "rate": 12}},
      "left": {"type": "test.pass"}, "right": {"type": "test.pass"},
      "fail": {"type": "test.fail", "params": {"every": 7}},
      "add": {"type": "test.add"},
      "slowpass": {"type": "test.pass"},
      "log": {"type": "io.jsonl_sink", "params": {"path": ")"
       << out.string() << R"("}}},
    "edges": [["fast.out", "left.in"], ["fast.out", "right.in"], ["right.out", "fail.in"],
              ["left.out", "add.a"], ["fail.out", "add.b"], ["slow.out", "add.bias"],
              ["slow.out", "slowpass.in"],
              ["add.out", "log.in"], ["slowpass.out", "log.in2"], ["fail.out", "log.in3"]]})";
  auto g = graph_from(text.str());
  RunOptions opt;
  opt.deterministic = true;
  opt.threads = threads;
  {
    Runtime rt(test_registry(), g, opt);
    rt.run();
  }
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST_F(RuntimeTest, DeterministicModeIsByteIdenticalAcrossThreadCounts) {
  auto dir = std::filesystem::temp_directory_path();
  std::string one = run_two_source_graph(1, dir / "fovea_det_1.jsonl");
  std::string two = run_two_source_graph(2, dir / "fovea_det_2.jsonl");
  std::string again = run_two_source_graph(2, dir / "fovea_det_3.jsonl");
  EXPECT_GT(std::count(one.begin(), one.end(), '\n'), 100);
  EXPECT_NE(one.find("node.error"), std::string::npos) << "the failing branch's events are recorded";
  EXPECT_NE(one.find("\"bias\":null"), std::string::npos) << "a latest input reads absent before its first packet";
  EXPECT_EQ(one, two);
  EXPECT_EQ(two, again);
}

// Two nodes of one wave that can only finish when both are inside process() at the same time.
TEST_F(RuntimeTest, IndependentNodesOfAWaveRunConcurrently) {
  auto g = graph_from(R"({"fovea": 1, "nodes": {
      "src": {"type": "test.counter", "params": {"count": 5}},
      "a": {"type": "test.meet", "params": {"partner": "b", "timeout": 20}},
      "b": {"type": "test.meet", "params": {"partner": "a", "timeout": 20}},
      "sa": {"type": "test.collect"}, "sb": {"type": "test.collect"}},
    "edges": [["src.out", "a.in"], ["src.out", "b.in"], ["a.out", "sa.in"], ["b.out", "sb.in"]]})");
  for (bool deterministic : {true, false}) {
    Collector::get().reset();
    Rendezvous::get().reset();
    RunOptions opt;
    opt.deterministic = deterministic;
    opt.threads = 2;
    Runtime rt(test_registry(), g, opt);
    int errors = 0;
    rt.bus().subscribe({"node.error"}, {}, [&](const Event&) { ++errors; });
    rt.run();
    EXPECT_EQ(errors, 0) << "a and b never ran at the same time (deterministic=" << deterministic << ")";
    EXPECT_EQ(Collector::get().seqs("sa").size(), 5u);
    EXPECT_EQ(Collector::get().seqs("sb").size(), 5u);
  }
}

// Periods are binary fractions so that stepped clock times equal frame times exactly.
// A live source feeding a slow node: while the node is busy, newer frames replace older ones
// waiting for a slot, and each replaced frame is counted (DESIGN §5). The test steps the clock.
TEST_F(RuntimeTest, LiveSourceDropsOldestFramesWhenTheGraphFallsBehind) {
  TestGate::get("live").reset();
  auto g = graph_from(R"({"fovea": 1, "nodes": {
      "cam": {"type": "test.live", "params": {"period": 0.125}},
      "slow": {"type": "test.block", "params": {"gate": "live"}},
      "sink": {"type": "test.collect"}},
    "edges": [["cam.out", "slow.in"], ["slow.out", "sink.in"]]})");
  ManualClock clock;
  RunOptions opt;
  opt.threads = 2;
  opt.max_in_flight = 1;
  opt.live_queue = 1;
  opt.max_frames = 11;
  opt.clock = &clock;
  Runtime rt(test_registry(), g, opt);
  rt.start();
  TestGate::get("live").wait_for_waiting(1);  // frame 0 is inside the slow node
  for (int k = 1; k <= 9; ++k) {
    clock.wait_for_sleepers(1);  // the camera waits for its next frame time
    clock.advance(0.125);        // frame k is captured; 1..8 get replaced by newer ones
  }
  clock.wait_for_sleepers(1);  // frame 9 is queued; the camera waits for frame 10
  EXPECT_EQ(rt.drops(), 8);
  TestGate::get("live").open();
  Collector::get().wait_for("sink", 2);  // frames 0 and 9 are through: the graph is idle
  clock.advance(0.125);                  // frame 10
  rt.wait();
  EXPECT_EQ(Collector::get().seqs("sink"), (std::vector<int64_t>{0, 9, 10}));
  EXPECT_EQ(rt.drops(), 8);
  auto stats = rt.stats();
  auto cam = std::find_if(stats.begin(), stats.end(), [](const NodeStats& s) { return s.node == "cam"; });
  EXPECT_EQ(cam->drops, 8);
}

TEST_F(RuntimeTest, FileSourceInTheSameSetUpLosesNothing) {
  TestGate::get("file").reset();
  auto g = graph_from(R"({"fovea": 1, "nodes": {
      "cam": {"type": "test.counter", "params": {"count": 10, "rate": 8}},
      "slow": {"type": "test.block", "params": {"gate": "file"}},
      "sink": {"type": "test.collect"}},
    "edges": [["cam.out", "slow.in"], ["slow.out", "sink.in"]]})");
  ManualClock clock;
  RunOptions opt;
  opt.threads = 2;
  opt.max_in_flight = 1;
  opt.clock = &clock;
  Runtime rt(test_registry(), g, opt);
  rt.start();
  TestGate::get("file").wait_for_waiting(1);
  clock.wait_for_sleepers(1);
  clock.advance(0.125);  // frame 1 is due, but the graph is busy: the source waits for a slot
  TestGate::get("file").open();
  for (int k = 2; k <= 10; ++k) {
    clock.wait_for_sleepers(1);
    clock.advance(0.125);
  }
  rt.wait();
  auto seqs = Collector::get().seqs("sink");
  ASSERT_EQ(seqs.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(seqs[static_cast<size_t>(i)], i);
  EXPECT_EQ(rt.drops(), 0);
}

TEST_F(RuntimeTest, DeterministicModeNeverDrops) {
  auto g = graph_from(R"({"fovea": 1, "nodes": {
      "cam": {"type": "test.live", "params": {"period": 0.01}},
      "p": {"type": "test.pass"}, "sink": {"type": "test.collect"}},
    "edges": [["cam.out", "p.in"], ["p.out", "sink.in"]]})");
  RunOptions opt;
  opt.deterministic = true;
  opt.max_frames = 50;
  Runtime rt(test_registry(), g, opt);
  rt.run();
  EXPECT_EQ(Collector::get().seqs("sink").size(), 50u);
  EXPECT_EQ(rt.drops(), 0);
}

TEST_F(RuntimeTest, AFailingNodeReportsEachFailureAndTheRestKeepsRunning) {
  auto g = graph_from(R"({"fovea": 1, "nodes": {
      "src": {"type": "test.counter", "params": {"count": 100}},
      "bad": {"type": "test.fail", "params": {"every": 10}},
      "after": {"type": "test.pass"},
      "good": {"type": "test.pass"},
      "sbad": {"type": "test.collect"}, "sgood": {"type": "test.collect"}},
    "edges": [["src.out", "bad.in"], ["bad.out", "after.in"], ["after.out", "sbad.in"],
              ["src.out", "good.in"], ["good.out", "sgood.in"]]})");
  RunOptions opt;
  opt.threads = 2;
  Runtime rt(test_registry(), g, opt);
  std::vector<Event> errors;
  rt.bus().subscribe({"node.*"}, {}, [&](const Event& e) { errors.push_back(e); });
  rt.run();
  ASSERT_EQ(errors.size(), 10u);
  EXPECT_EQ(errors[0].name, "node.error");
  EXPECT_EQ(errors[0].node, "bad");
  EXPECT_EQ(errors[0].seq, 9);
  EXPECT_EQ(errors[0].payload["message"], "planned failure 1");
  EXPECT_EQ(Collector::get().seqs("sgood").size(), 100u);
  EXPECT_EQ(Collector::get().seqs("sbad").size(), 90u) << "dependents skip the failed waves";
  auto stats = rt.stats();
  auto after = std::find_if(stats.begin(), stats.end(), [](const NodeStats& s) { return s.node == "after"; });
  EXPECT_EQ(after->skips, 10);
}

TEST_F(RuntimeTest, EventsArePublishedInWaveOrder) {
  auto g = graph_from(R"({"fovea": 1, "nodes": {
      "src": {"type": "test.counter", "params": {"count": 300}},
      "f": {"type": "test.fail", "params": {"every": 3}},
      "sink": {"type": "test.collect"}},
    "edges": [["src.out", "f.in"], ["f.out", "sink.in"]]})");
  RunOptions opt;
  opt.threads = 2;
  opt.max_in_flight = 6;
  Runtime rt(test_registry(), g, opt);
  std::vector<int64_t> seqs;
  rt.bus().subscribe({"node.error"}, {"f"}, [&](const Event& e) { seqs.push_back(e.seq); });
  rt.run();
  ASSERT_EQ(seqs.size(), 100u);
  EXPECT_TRUE(std::is_sorted(seqs.begin(), seqs.end()));
}

TEST_F(RuntimeTest, StopEndsARunOfALiveSource) {
  auto g = graph_from(R"({"fovea": 1, "nodes": {
      "cam": {"type": "test.live", "params": {"period": 0.001}}, "sink": {"type": "test.collect"}},
    "edges": [["cam.out", "sink.in"]]})");
  Runtime rt(test_registry(), g, {});
  rt.on_wave([&](const WaveMeta& m) {
    if (m.seq >= 20) rt.stop();  // >=: a live source may drop frame 20 itself
  });
  rt.start();
  rt.wait();
  auto seqs = Collector::get().seqs("sink");  // a live source may drop: count by seq, not size
  ASSERT_FALSE(seqs.empty());
  EXPECT_GE(seqs.back(), 20);
}

TEST_F(RuntimeTest, ConfigureFailureNamesTheNode) {
  auto g = graph_from(R"({"fovea": 1, "nodes": {
      "cam": {"type": "io.image_folder", "params": {"path": "/nonexistent/fovea"}}, "sink": {"type": "test.collect"}},
    "edges": [["cam.image", "sink.in"]]})");
  try {
    Runtime rt(test_registry(), g, {});
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cam (io.image_folder)"), std::string::npos) << e.what();
  }
}

TEST_F(RuntimeTest, LatestFeedbackLoopIsLegal) {
  auto errors = problems_of(R"({"fovea": 1, "nodes": {
      "src": {"type": "test.counter"}, "add": {"type": "test.add"}, "p": {"type": "test.pass"}},
    "edges": [["src.out", "add.a"], ["add.out", "p.in"], ["p.out", "add.bias"]]})");
  EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : format(errors[0]));
  auto g = graph_from(R"({"fovea": 1, "nodes": {
      "src": {"type": "test.counter", "params": {"count": 4}}, "add": {"type": "test.add"},
      "p": {"type": "test.pass"}, "sink": {"type": "test.collect"}},
    "edges": [["src.out", "add.a"], ["add.out", "p.in"], ["p.out", "add.bias"], ["add.out", "sink.in"]]})");
  RunOptions opt;
  opt.deterministic = true;
  Runtime rt(test_registry(), g, opt);
  rt.run();
  auto out = Collector::get().packets("sink");
  ASSERT_EQ(out.size(), 4u);
  EXPECT_TRUE(out[0].as<JsonValue>().value["bias"].is_null());
  EXPECT_EQ(out[1].as<JsonValue>().value["bias"], nullptr) << "the loop feeds back the add's own output, which has no n";
}

}  // namespace
}  // namespace fovea::testing
