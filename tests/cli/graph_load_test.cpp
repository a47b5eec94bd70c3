// In-process tests of graph loading and validation (engine/graph.hpp): includes with overrides
// and removals, path resolution, placeholders, --set, strict JSON, every problem at once, and
// which cycles are legal. The malformed files of tests/data/bad_graphs/ go through the CLI in
// bad_graphs_test.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/graph.hpp"
#include "operators/register.hpp"
#include "tests/cli/temp_dir.hpp"

namespace fovea {
namespace {

namespace fs = std::filesystem;

// A temporary folder of graph files, and the builtin registry.
class GraphFiles : public ::testing::Test {
 protected:
  void SetUp() override { register_builtin_operators(registry_); }

  fs::path write(const std::string& rel, const std::string& text) {
    fs::path p = dir_ / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }
  // Loads and validates; fails the test with every diagnostic when there is one.
  GraphSpec load_ok(const fs::path& file, const LoadOptions& options = {}) {
    LoadResult r = load_and_validate(file, registry_, options);
    std::string all;
    for (const auto& d : r.errors) all += format(d) + "\n";
    EXPECT_TRUE(r.ok()) << all;
    return r.graph;
  }
  // Loads text that must load, then validates it.
  Diagnostics validate_text(const std::string& text) {
    LoadResult r = load_graph_text(text, "inline.json", dir_);
    EXPECT_TRUE(r.ok()) << messages(r.errors);
    return validate_graph(r.graph, registry_);
  }
  static std::string messages(const Diagnostics& d) {
    std::string all;
    for (const auto& e : d) all += format(e) + "\n";
    return all;
  }
  std::string dir(const std::string& rel = "") const { return (dir_ / rel).lexically_normal().string(); }

  test::TempDir tmp_{"fovea-graph-load"};
  const fs::path& dir_ = tmp_.path();
  Registry registry_;
};

// A camera and an opening in sub/base.json, for the include tests.
constexpr const char* kBase = R"({
  "fovea": 1,
  "name": "base",
  "nodes": {
    "cam":  {"type": "io.image_folder", "params": {"path": "frames"}},
    "open": {"type": "morph.filter", "params": {"op": "open", "size": 5, "shape": "rect"}},
    "log":  {"type": "io.jsonl_sink", "params": {"path": "log.jsonl"}}
  },
  "edges": [["cam.image", "open.image"], ["open.image", "log.in"]]
})";

TEST_F(GraphFiles, IncludeOverridesParametersKeyByKey) {
  write("sub/base.json", kBase);
  auto top = write("top.json", R"({
    "fovea": 1, "name": "top", "include": ["sub/base.json"],
    "nodes": {"open": {"params": {"size": 9}}}
  })");
  GraphSpec g = load_ok(top);
  const json& p = g.nodes.at("open").params;
  EXPECT_EQ(p["size"], 9);        // overridden
  EXPECT_EQ(p["op"], "open");     // kept from the included file
  EXPECT_EQ(p["shape"], "rect");  // kept
  EXPECT_EQ(p["iterations"], 1);  // default filled in by validation
  EXPECT_EQ(g.nodes.at("open").type, "morph.filter");
  EXPECT_EQ(g.nodes.at("open").param_origin.at("size").pointer, "/nodes/open/params/size");
  EXPECT_EQ(fs::path(g.nodes.at("open").param_origin.at("size").file).filename(), "top.json");
  EXPECT_EQ(fs::path(g.nodes.at("open").param_origin.at("op").file).filename(), "base.json");
  EXPECT_EQ(g.edges.size(), 2U);
  EXPECT_EQ(g.name, "top");  // the including file names the graph
}

TEST_F(GraphFiles, IncludedNodeGivenAnotherTypeIsReplacedWhole) {
  write("sub/base.json", kBase);
  auto top = write("top.json", R"({
    "fovea": 1, "include": ["sub/base.json"],
    "nodes": {"open": {"type": "color.convert", "params": {"to": "hsv"}}}
  })");
  GraphSpec g = load_ok(top);
  EXPECT_EQ(g.nodes.at("open").type, "color.convert");
  EXPECT_EQ(g.nodes.at("open").params, json({{"to", "hsv"}}));  // nothing of morph.filter's params left
}

TEST_F(GraphFiles, RemoveDropsAnIncludedNodeWithItsEdges) {
  write("sub/base.json", kBase);
  auto top = write("top.json", R"({
    "fovea": 1, "include": ["sub/base.json"], "remove": ["open"],
    "nodes": {"gray": {"type": "color.convert", "params": {"to": "gray"}}},
    "edges": [["cam.image", "gray.image"], ["gray.image", "log.in"]]
  })");
  GraphSpec g = load_ok(top);
  EXPECT_FALSE(g.nodes.contains("open"));
  ASSERT_EQ(g.edges.size(), 2U);
  for (const auto& e : g.edges) {
    EXPECT_NE(e.from.node, "open");
    EXPECT_NE(e.to.node, "open");
  }
  EXPECT_EQ(g.edges[0].from.str(), "cam.image");
  EXPECT_EQ(g.edges[0].to.str(), "gray.image");
}

TEST_F(GraphFiles, RemovedIdMayBeDeclaredAgain) {
  write("sub/base.json", kBase);
  auto top = write("top.json", R"({
    "fovea": 1, "include": ["sub/base.json"], "remove": ["open"],
    "nodes": {"open": {"type": "morph.filter", "params": {"op": "close"}}},
    "edges": [["cam.image", "open.image"], ["open.image", "log.in"]]
  })");
  GraphSpec g = load_ok(top);
  EXPECT_EQ(g.nodes.at("open").params["op"], "close");
  EXPECT_EQ(g.nodes.at("open").params["size"], 3);  // the default, not the removed node's 5
}

TEST_F(GraphFiles, RelativePathsResolveAgainstTheDeclaringFilesFolder) {
  write("sub/base.json", kBase);
  auto top = write("top.json", R"({
    "fovea": 1, "include": ["sub/base.json"],
    "nodes": {"log": {"params": {"path": "out/log.jsonl"}}}
  })");
  GraphSpec g = load_ok(top);
  EXPECT_EQ(g.nodes.at("cam").params["path"], dir("sub/frames"));     // declared in sub/base.json
  EXPECT_EQ(g.nodes.at("log").params["path"], dir("out/log.jsonl"));  // overridden in top.json
  EXPECT_EQ(g.nodes.at("cam").base_dir.lexically_normal(), fs::path(dir("sub")));
}

TEST_F(GraphFiles, IncludesNestResolvingEachAgainstItsOwnFolder) {
  write("sub/base.json", kBase);
  write("sub/deeper/more.json", R"({"fovea": 1, "include": ["../base.json"],
    "nodes": {"frames": {"type": "io.image_writer", "params": {"path": "f_%04d.png"}}},
    "edges": [["open.image", "frames.image"]]})");
  auto top = write("top.json", R"({"fovea": 1, "include": ["sub/deeper/more.json"]})");
  GraphSpec g = load_ok(top);
  EXPECT_EQ(g.nodes.at("cam").params["path"], dir("sub/frames"));
  EXPECT_EQ(g.nodes.at("frames").params["path"], dir("sub/deeper/f_%04d.png"));
  EXPECT_EQ(g.edges.size(), 3U);
}

TEST_F(GraphFiles, AbsolutePathsAndStdoutStayAsWritten) {
  auto top = write("top.json", R"({"fovea": 1, "nodes": {
    "cam": {"type": "io.image_folder", "params": {"path": "/data/frames/"}},
    "log": {"type": "io.jsonl_sink", "params": {"path": "-"}}},
    "edges": [["cam.file", "log.in"]]})");
  GraphSpec g = load_ok(top);
  EXPECT_EQ(g.nodes.at("cam").params["path"], "/data/frames/");
  EXPECT_EQ(g.nodes.at("log").params["path"], "-");
}

TEST_F(GraphFiles, WholeStringPlaceholderBecomesTheArgumentsJsonValue) {
  auto top = write("top.json", R"({
    "fovea": 1, "args": {"size": 7, "events": ["node.*", "graph.changed"], "op": "dilate"},
    "nodes": {
      "cam":  {"type": "io.image_folder", "params": {"path": "frames"}},
      "open": {"type": "morph.filter", "params": {"size": "${size}", "op": "${op}"}},
      "log":  {"type": "io.jsonl_sink", "params": {"events": "${events}"}}
    },
    "edges": [["cam.image", "open.image"], ["open.image", "log.in"]]
  })");
  GraphSpec g = load_ok(top);
  EXPECT_EQ(g.nodes.at("open").params["size"], 7);
  EXPECT_TRUE(g.nodes.at("open").params["size"].is_number_integer());
  EXPECT_EQ(g.nodes.at("open").params["op"], "dilate");
  EXPECT_EQ(g.nodes.at("log").params["events"], json({"node.*", "graph.changed"}));
}

TEST_F(GraphFiles, PlaceholderInsideAStringIsSplicedAsText) {
  auto top = write("top.json", R"({
    "fovea": 1, "args": {"out": "/tmp/run", "n": 3, "name": "cam"},
    "name": "${name}-run-${n}",
    "nodes": {
      "cam":    {"type": "io.image_folder", "params": {"path": "frames"}},
      "frames": {"type": "io.image_writer", "params": {"path": "${out}/${name}_%04d.png"}}
    },
    "edges": [["cam.image", "frames.image"]]
  })");
  GraphSpec g = load_ok(top);
  EXPECT_EQ(g.nodes.at("frames").params["path"], "/tmp/run/cam_%04d.png");
  EXPECT_EQ(g.name, "cam-run-3");  // a number is spliced as its JSON text
}

TEST_F(GraphFiles, CallerArgumentsOverrideDefaultsAndReachIncludedFiles) {
  write("sub/part.json", R"({"fovea": 1, "args": {"size": 3},
    "nodes": {"open": {"type": "morph.filter", "params": {"size": "${size}"}}}})");
  auto top = write("top.json", R"({"fovea": 1, "args": {"size": 5}, "include": ["sub/part.json"],
    "nodes": {"cam": {"type": "io.image_folder", "params": {"path": "frames"}}},
    "edges": [["cam.image", "open.image"]]})");
  EXPECT_EQ(load_ok(top).nodes.at("open").params["size"], 5);  // the includer's default wins
  LoadOptions o;
  o.args["size"] = 11;
  EXPECT_EQ(load_ok(top, o).nodes.at("open").params["size"], 11);  // --arg wins over both
}

TEST_F(GraphFiles, PlaceholderWithoutValueIsReportedWhereItIsWritten) {
  auto top = write("top.json", R"({"fovea": 1, "nodes": {
    "cam": {"type": "io.image_folder", "params": {"path": "${folder}/x"}}}})");
  LoadResult r = load_graph_file(top);
  ASSERT_EQ(r.errors.size(), 1U) << messages(r.errors);
  EXPECT_EQ(r.errors[0].pointer, "/nodes/cam/params/path");
  EXPECT_NE(r.errors[0].message.find("--arg folder=VALUE"), std::string::npos);
}

TEST_F(GraphFiles, SetOverridesAParameterAfterIncludesAndOverrides) {
  write("sub/base.json", kBase);
  auto top = write("top.json", R"({"fovea": 1, "include": ["sub/base.json"],
    "nodes": {"open": {"params": {"size": 9}}}})");
  LoadOptions o;
  o.sets = {{"open.size", 13}, {"open.op", "dilate"}, {"cam.path", "elsewhere"}};
  GraphSpec g = load_ok(top, o);
  EXPECT_EQ(g.nodes.at("open").params["size"], 13);
  EXPECT_EQ(g.nodes.at("open").params["op"], "dilate");
  EXPECT_EQ(g.nodes.at("open").params["shape"], "rect");
  // A --set path is relative to the working directory, not to a graph file.
  EXPECT_EQ(g.nodes.at("cam").params["path"], (fs::current_path() / "elsewhere").lexically_normal().string());
}

TEST_F(GraphFiles, SetProblemsNameTheSetAndThePointer) {
  write("sub/base.json", kBase);
  auto top = write("top.json", R"({"fovea": 1, "include": ["sub/base.json"]})");
  LoadOptions o;
  o.sets = {{"nosuch.size", 3}};
  LoadResult r = load_and_validate(top, registry_, o);
  ASSERT_EQ(r.errors.size(), 1U) << messages(r.errors);
  EXPECT_EQ(r.errors[0].file, "--set");
  EXPECT_NE(r.errors[0].message.find("no node \"nosuch\""), std::string::npos);

  o.sets = {{"open.size", 0}, {"open.sise", 3}};
  r = load_and_validate(top, registry_, o);
  ASSERT_EQ(r.errors.size(), 2U) << messages(r.errors);
  std::string all = messages(r.errors);
  EXPECT_NE(all.find("--set: /nodes/open/params/size: 0 is out of range [1, 99]"), std::string::npos) << all;
  EXPECT_NE(all.find("--set: /nodes/open/params/sise: unknown parameter \"sise\""), std::string::npos) << all;
}

TEST_F(GraphFiles, ValidationReportsEveryProblemAtOnce) {
  Diagnostics d = validate_text(R"({"fovea": 1, "nodes": {
      "cam":  {"type": "io.image_folder", "params": {"path": "x", "rate": -1}},
      "conv": {"type": "color.convert", "params": {"to": "lab"}},
      "open": {"type": "morph.fliter"},
      "w":    {"type": "io.image_writer"}},
    "edges": [["cam.image", "conv.image"], ["conv.image", "w.image"], ["cam.file", "conv.image"]]})");
  std::string all = messages(d);
  ASSERT_EQ(d.size(), 5U) << all;
  EXPECT_NE(all.find("inline.json: /nodes/cam/params/rate: -1 is out of range [0, inf]"), std::string::npos) << all;
  EXPECT_NE(all.find("/nodes/conv/params/to: \"lab\" is not one of gray, hsv, ncc"), std::string::npos) << all;
  EXPECT_NE(all.find("/nodes/open/type: unknown node type \"morph.fliter\" (did you mean \"morph.filter\"?)"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("/nodes/w: missing required parameter \"path\""), std::string::npos) << all;
  EXPECT_NE(all.find("/edges/2: type mismatch: cam.file is text but conv.image takes image"), std::string::npos) << all;
}

TEST_F(GraphFiles, SyntaxErrorsCarryLineAndColumn) {
  LoadResult r = load_graph_text("{\n  \"fovea\": 1,\n  \"nodes\": {\"a\" {}}\n}\n", "broken.json", dir_);
  ASSERT_EQ(r.errors.size(), 1U) << messages(r.errors);
  EXPECT_EQ(r.errors[0].line, 3);
  EXPECT_EQ(r.errors[0].column, 17);  // the unexpected "{", counted from 1
  EXPECT_EQ(format(r.errors[0]).rfind("broken.json:3:17: not valid JSON: ", 0), 0U) << format(r.errors[0]);
}

TEST(GraphStrictJson, DuplicateKeysAreErrorsWithTheirPointer) {
  json doc;
  std::vector<JsonError> errors;
  EXPECT_FALSE(
      parse_json_strict(R"({"a": [1, {"k": 1, "m": {"x": 0}, "k": 2}], "b": {"~/": 1, "~/": 2}})", doc, errors));
  ASSERT_EQ(errors.size(), 2U);
  EXPECT_EQ(errors[0].pointer, "/a/1/k");
  EXPECT_EQ(errors[1].pointer, "/b/~0~1");  // RFC 6901 escapes
  EXPECT_EQ(doc["a"][1]["k"], 2);           // the document is still built, for the other checks
}

TEST(GraphStrictJson, TrailingTextAndEmptyInputAreSyntaxErrors) {
  json doc;
  std::vector<JsonError> errors;
  EXPECT_FALSE(parse_json_strict("{} {}", doc, errors));
  EXPECT_FALSE(parse_json_strict("", doc, errors));
  ASSERT_EQ(errors.size(), 2U);
  EXPECT_EQ(errors[0].line, 1);
  EXPECT_EQ(errors[0].column, 4);
}

TEST_F(GraphFiles, IncludeCycleThroughTheTopFileIsReported) {
  auto top = write("top.json", R"({"fovea": 1, "include": ["sub/back.json"]})");
  write("sub/back.json", R"({"fovea": 1, "include": ["../top.json"]})");
  LoadResult r = load_graph_file(top);
  ASSERT_EQ(r.errors.size(), 1U) << messages(r.errors);
  EXPECT_EQ(r.errors[0].pointer, "/include/0");
  EXPECT_NE(r.errors[0].message.find("include cycle: top.json → back.json → top.json"), std::string::npos)
      << r.errors[0].message;
}

TEST_F(GraphFiles, PartIncludedTwiceIsNotACycleAndAddsItsEdgesOnce) {
  write("sub/cam.json", R"({"fovea": 1, "nodes": {
    "cam":  {"type": "io.image_folder", "params": {"path": "f"}},
    "gray": {"type": "color.convert"}}, "edges": [["cam.image", "gray.image"]]})");
  write("sub/a.json", R"({"fovea": 1, "include": ["cam.json"]})");
  write("sub/b.json", R"({"fovea": 1, "include": ["cam.json"]})");
  auto top = write("top.json", R"({"fovea": 1, "include": ["sub/a.json", "sub/b.json"]})");
  GraphSpec g = load_ok(top);
  EXPECT_EQ(g.nodes.size(), 2U);
  EXPECT_EQ(g.edges.size(), 1U);
}

// A registry with one extra node type that has a `latest` input (no builtin operator has one
// yet); validation is all this test needs, so the factory is never called.
void add_feedback_type(Registry& r) {
  NodeSpec s;
  s.type = "test.feedback";
  s.doc = "in (trigger) and fb (latest) → out";
  s.inputs = {{"in", "image", InputMode::trigger, "frame", false},
              {"fb", "image", InputMode::latest, "fed back", true}};
  s.outputs = {{"out", "image", InputMode::trigger, "frame", false}};
  r.add(s, [] { return std::unique_ptr<Node>(); });
}

TEST_F(GraphFiles, CycleThroughALatestInputIsALegalFeedbackLoop) {
  add_feedback_type(registry_);
  Diagnostics d = validate_text(R"({"fovea": 1, "nodes": {
      "cam":  {"type": "io.image_folder", "params": {"path": "x"}},
      "gaze": {"type": "test.feedback"},
      "conv": {"type": "color.convert"}},
    "edges": [["cam.image", "gaze.in"], ["gaze.out", "conv.image"], ["conv.image", "gaze.fb"]]})");
  EXPECT_TRUE(d.empty()) << messages(d);
}

TEST_F(GraphFiles, LatestInputMayComeFromAnotherSource) {
  add_feedback_type(registry_);
  Diagnostics d = validate_text(R"({"fovea": 1, "nodes": {
      "cam1": {"type": "io.image_folder", "params": {"path": "x"}},
      "cam2": {"type": "io.image_folder", "params": {"path": "y"}},
      "gaze": {"type": "test.feedback"}},
    "edges": [["cam1.image", "gaze.in"], ["cam2.image", "gaze.fb"]]})");
  EXPECT_TRUE(d.empty()) << messages(d);
}

TEST_F(GraphFiles, SameLoopThroughTriggerInputsIsAnError) {
  add_feedback_type(registry_);
  Diagnostics d = validate_text(R"({"fovea": 1, "nodes": {
      "cam":  {"type": "io.image_folder", "params": {"path": "x"}},
      "gaze": {"type": "test.feedback"},
      "conv": {"type": "color.convert"},
      "open": {"type": "morph.filter"}},
    "edges": [["cam.image", "gaze.fb"], ["gaze.out", "conv.image"], ["conv.image", "open.image"],
              ["open.image", "gaze.in"]]})");
  ASSERT_EQ(d.size(), 1U) << messages(d);
  EXPECT_NE(d[0].message.find("cycle of trigger edges"), std::string::npos) << d[0].message;
  EXPECT_NE(d[0].message.find("conv → open → gaze → conv"), std::string::npos) << d[0].message;
}

TEST_F(GraphFiles, CanonicalJsonRoundTrips) {
  write("sub/base.json", kBase);
  GraphSpec g = load_ok(write("top.json", R"({"fovea": 1, "name": "t", "include": ["sub/base.json"]})"));
  json j = g.to_json();
  EXPECT_EQ(j["fovea"], 1);
  EXPECT_EQ(j["nodes"]["open"]["params"]["size"], 5);
  EXPECT_EQ(j["edges"][0], json({"cam.image", "open.image"}));
  LoadResult again = load_graph_text(j.dump(), "canonical.json", dir_);
  ASSERT_TRUE(again.ok()) << messages(again.errors);
  EXPECT_EQ(again.graph.to_json(), j);
}

}  // namespace
}  // namespace fovea
