// io.jsonl_sink: packet and event lines with the fields of DESIGN §13, in order; event filters.

#include <fstream>
#include <string>
#include <vector>

#include "operator_test_support.hpp"

namespace fovea::testing {
namespace {

using ordered_json = nlohmann::ordered_json;

std::vector<ordered_json> read_lines(const std::filesystem::path& file) {
  std::vector<ordered_json> lines;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) lines.push_back(ordered_json::parse(line));
  return lines;
}

std::vector<std::string> keys(const ordered_json& j) {
  std::vector<std::string> k;
  for (const auto& item : j.items()) k.push_back(item.key());
  return k;
}

MetaPtr wave(int64_t seq, Pose pose = {}) {
  auto m = std::make_shared<WaveMeta>();
  m->source = "cam";
  m->seq = seq;
  m->stamp = 0.25 * static_cast<double>(seq);
  m->epoch = 3;
  m->pose = pose;
  return m;
}

Event event(std::string name, int64_t seq) {
  Event e;
  e.name = std::move(name);
  e.node = "tracker";
  e.seq = seq;
  e.epoch = 2;
  e.stamp = 1.5;
  e.payload = {{"id", 7}};
  return e;
}

NodeHarness sink(const std::filesystem::path& file, json more = json::object()) {
  more["path"] = file.string();
  return NodeHarness(builtin_registry(), "io.jsonl_sink", more);
}

TEST(JsonlSink, DeclaresFourOptionalAnyInputs) {
  const NodeSpec* spec = builtin_registry().find("io.jsonl_sink");
  ASSERT_NE(spec, nullptr);
  ASSERT_EQ(spec->inputs.size(), 4u);
  for (const auto& in : spec->inputs) {
    EXPECT_EQ(in.type, "any");
    EXPECT_TRUE(in.optional);
    EXPECT_EQ(in.mode, InputMode::trigger);
  }
  EXPECT_TRUE(spec->outputs.empty());
  EXPECT_EQ(spec->param("path")->default_value, "-");
  EXPECT_EQ(spec->param("events")->default_value, json::array({"*"}));
}

TEST(JsonlSink, WritesOneLinePerPacketWithTheProducerAndTheWave) {
  ScratchDir dir;
  const auto file = dir / "logs/run/out.jsonl";
  const Origin producer{"blobs", "blobs"};
  {
    NodeHarness h = sink(file);
    Blob blob;
    blob.bbox = {1, 2, 3, 4};
    blob.centroid = {2.5, 4};
    blob.size = 12;
    blob.color = "red";
    Pose pose;
    pose.pan = 0.5;
    h.push_packet("in", Packet::make<Blobs>(wave(4, pose), Blobs{blob}, &producer));
    h.push_packet("in3", Packet::make<Text>(wave(4), Text{"hello"}));
    ASSERT_TRUE(h.step()) << h.error();
    ASSERT_TRUE(h.step()) << h.error();  // no packets: no lines
  }
  const auto lines = read_lines(file);
  ASSERT_EQ(lines.size(), 2u);

  const ordered_json& a = lines[0];
  EXPECT_EQ(keys(a), (std::vector<std::string>{"node", "port", "source", "seq", "stamp", "epoch", "type", "value",
                                               "pose"}));
  EXPECT_EQ(a["node"], "blobs");
  EXPECT_EQ(a["port"], "blobs");
  EXPECT_EQ(a["source"], "cam");
  EXPECT_EQ(a["seq"], 4);
  EXPECT_EQ(a["stamp"], 1.0);
  EXPECT_EQ(a["epoch"], 3);
  EXPECT_EQ(a["type"], "blobs");
  ASSERT_EQ(a["value"].size(), 1u);
  EXPECT_EQ(a["value"][0]["bbox"], ordered_json::array({1, 2, 3, 4}));
  EXPECT_EQ(a["value"][0]["color"], "red");
  EXPECT_EQ(a["pose"], ordered_json({{"pan", 0.5}}));

  const ordered_json& b = lines[1];
  EXPECT_EQ(keys(b), (std::vector<std::string>{"node", "port", "source", "seq", "stamp", "epoch", "type", "value"}));
  EXPECT_EQ(b["node"], "");
  EXPECT_EQ(b["port"], "");
  EXPECT_EQ(b["type"], "text");
  EXPECT_EQ(b["value"], "hello");
}

TEST(JsonlSink, SummarisesImagesAndMasks) {
  ScratchDir dir;
  {
    NodeHarness h = sink(dir / "out.jsonl");
    cv::Mat mask(4, 5, CV_8UC1, cv::Scalar(0));
    mask(cv::Rect(0, 0, 2, 3)) = 255;
    h.push("in", cv::Mat(4, 5, CV_8UC3));
    h.push("in2", Masks{{"red", mask}});
    ASSERT_TRUE(h.step()) << h.error();
  }
  const auto lines = read_lines(dir / "out.jsonl");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["type"], "image");
  EXPECT_EQ(json::parse(lines[0]["value"].dump()), json::parse(R"({"width":5,"height":4,"channels":3,"depth":"u8"})"));
  EXPECT_EQ(lines[1]["type"], "mask");
  EXPECT_EQ(lines[1]["value"][0]["name"], "red");
  EXPECT_EQ(lines[1]["value"][0]["pixels"], 6);
}

TEST(JsonlSink, RecordsEventsMatchingItsPatterns) {
  ScratchDir dir;
  {
    NodeHarness h = sink(dir / "events.jsonl", {{"events", {"track.*", "node.error"}}});
    h.bus().publish(event("track.lost", 9));
    h.bus().publish(event("blob.found", 10));
    h.bus().publish(event("node.error", 11));
    h.node().deactivate();  // unsubscribes: later events are not recorded
    h.bus().publish(event("track.found", 12));
  }
  const auto lines = read_lines(dir / "events.jsonl");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(keys(lines[0]), (std::vector<std::string>{"event", "node", "seq", "epoch", "stamp", "payload"}));
  EXPECT_EQ(lines[0]["event"], "track.lost");
  EXPECT_EQ(lines[0]["node"], "tracker");
  EXPECT_EQ(lines[0]["seq"], 9);
  EXPECT_EQ(lines[0]["epoch"], 2);
  EXPECT_EQ(lines[0]["stamp"], 1.5);
  EXPECT_EQ(lines[0]["payload"], ordered_json({{"id", 7}}));
  EXPECT_EQ(lines[1]["event"], "node.error");
}

TEST(JsonlSink, RecordsEveryEventByDefaultAndNoneWithAnEmptyList) {
  ScratchDir dir;
  {
    NodeHarness all = sink(dir / "all.jsonl");
    NodeHarness none = sink(dir / "none.jsonl", {{"events", json::array()}});
    all.bus().publish(event("a", 1));
    all.bus().publish(event("b.c", 2));
    none.bus().publish(event("a", 1));
  }
  EXPECT_EQ(read_lines(dir / "all.jsonl").size(), 2u);
  EXPECT_TRUE(std::filesystem::exists(dir / "none.jsonl"));
  EXPECT_EQ(read_lines(dir / "none.jsonl").size(), 0u);
}

TEST(JsonlSink, LinesAreFlushedAsTheyAreWritten) {
  ScratchDir dir;
  NodeHarness h = sink(dir / "live.jsonl");
  h.push("in", Text{"one"});
  ASSERT_TRUE(h.step());
  EXPECT_EQ(read_lines(dir / "live.jsonl").size(), 1u);  // while the sink is still open
}

TEST(JsonlSink, DashWritesToStandardOutput) {
  ::testing::internal::CaptureStdout();
  {
    NodeHarness h(builtin_registry(), "io.jsonl_sink");
    h.push("in", Text{"to stdout"});
    ASSERT_TRUE(h.step());
  }
  const std::string out = ::testing::internal::GetCapturedStdout();
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.back(), '\n');
  EXPECT_EQ(ordered_json::parse(out)["value"], "to stdout");
}

TEST(JsonlSink, UnwritableFileIsAConfigError) {
  ScratchDir dir;
  std::ofstream(dir / "file") << "x";
  EXPECT_THROW(sink(dir / "file/sub/out.jsonl"), ConfigError);  // a parent is a file
}

}  // namespace
}  // namespace fovea::testing
