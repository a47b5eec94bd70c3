// The colour table: the shipped table loads with the paper's colours; malformed tables are
// diagnostics naming the file and the JSON pointer; color.threshold refuses them at configure.

#include <fstream>

#include <opencv2/core.hpp>

#include "engine/graph.hpp"
#include "operator_test_support.hpp"
#include "operators/color/color_table.hpp"

namespace fovea::testing {
namespace {

const std::string kTable = FOVEA_SOURCE_DIR "/graphs/models/colors.json";

// Loads `text` as a table file; returns the diagnostics.
Diagnostics load_text(const ScratchDir& dir, const std::string& text, ColorTable& table) {
  const auto file = dir / "colors.json";
  std::ofstream(file) << text;
  return load_color_table(file, table);
}

// The single diagnostic of a table with one red entry `red`.
Diagnostic one_error(const std::string& red) {
  ScratchDir dir;
  ColorTable t;
  Diagnostics d = load_text(dir, R"({"version": 1, "doc": "", "colors": {"red": )" + red + "}}", t);
  EXPECT_EQ(d.size(), 1u);
  if (d.empty()) return {};
  EXPECT_EQ(d[0].file, (dir / "colors.json").string());
  return d[0];
}

TEST(ColorTable, ShippedTableHasThePapersColours) {
  ColorTable t;
  Diagnostics d = load_color_table(kTable, t);
  ASSERT_TRUE(d.empty()) << format(d[0]);
  EXPECT_EQ(t.version, 1);
  EXPECT_FALSE(t.doc.empty());
  for (const char* name : {"red", "green", "blue", "yellow", "brown", "orange", "pink", "lightgreen", "white", "black",
                           "lightorange", "turquoise", "lightblue"})
    EXPECT_NE(t.find(name), nullptr) << name;
  EXPECT_EQ(t.colors.size(), 13u);
  EXPECT_EQ(t.find("black")->space, ColorRule::Space::rgb);
  EXPECT_EQ(t.find("white")->space, ColorRule::Space::ncc);
  EXPECT_GT(t.find("white")->intensity[0], 500);  // white is the grey point plus an intensity
}

TEST(ColorTable, WrongTypeNamesItsPointer) {
  Diagnostic e = one_error(R"({"ncc": {"r": "high", "g": [0, 0.3]}})");
  EXPECT_EQ(e.pointer, "/colors/red/ncc/r");
  EXPECT_NE(e.message.find("interval"), std::string::npos) << e.message;
  EXPECT_EQ(one_error(R"({"rgb": {"r": [0, 10.5], "g": [0, 1], "b": [0, 1]}})").pointer, "/colors/red/rgb/r/1");
}

TEST(ColorTable, UnknownKeyIsAnError) {
  Diagnostic e = one_error(R"({"ncc": {"r": [0.5, 1], "g": [0, 0.3]}, "hsv": [0, 10]})");
  EXPECT_EQ(e.pointer, "/colors/red/hsv");
  EXPECT_NE(e.message.find("unknown key"), std::string::npos);
  EXPECT_EQ(one_error(R"({"ncc": {"r": [0.5, 1], "g": [0, 0.3], "b": [0, 1]}})").pointer, "/colors/red/ncc/b");
}

TEST(ColorTable, RectangleWithLoAboveHiIsAnError) {
  Diagnostic e = one_error(R"({"ncc": {"r": [0.7, 0.5], "g": [0, 0.3]}})");
  EXPECT_EQ(e.pointer, "/colors/red/ncc/r");
  EXPECT_NE(e.message.find("above"), std::string::npos) << e.message;
  EXPECT_EQ(one_error(R"({"ncc": {"r": [0.5, 1], "g": [0, 0.3]}, "intensity": [500, 100]})").pointer,
            "/colors/red/intensity");
}

TEST(ColorTable, OutOfRangeAndMissingBounds) {
  EXPECT_EQ(one_error(R"({"ncc": {"r": [0.5, 1.2], "g": [0, 0.3]}})").pointer, "/colors/red/ncc/r/1");
  EXPECT_EQ(one_error(R"({"ncc": {"r": [0.5, 1]}})").pointer, "/colors/red/ncc/g");
  EXPECT_EQ(one_error(R"({"ncc": {"r": [0.5, 1], "g": [0, 0.3]}, "intensity": [0, 800]})").pointer,
            "/colors/red/intensity/1");
}

TEST(ColorTable, NeedsExactlyOneSpace) {
  EXPECT_EQ(one_error(R"({"intensity": [0, 100]})").pointer, "/colors/red");
  EXPECT_EQ(one_error(R"({"ncc": {"r": [0, 1], "g": [0, 1]}, "rgb": {"r": [0, 1], "g": [0, 1], "b": [0, 1]}})").pointer,
            "/colors/red");
}

TEST(ColorTable, TopLevelProblems) {
  ScratchDir dir;
  ColorTable t;
  Diagnostics d = load_text(dir, R"({"doc": "x", "colors": {}, "extra": 1})", t);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].pointer, "/extra");
  EXPECT_EQ(d[1].pointer, "/version");
  EXPECT_EQ(d[2].pointer, "/colors");
  d = load_text(dir, R"({"version": 1, "colors": {"nocolor": {"rgb": {"r": [0, 1], "g": [0, 1], "b": [0, 1]}}}})", t);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].pointer, "/colors/nocolor");
  d = load_text(dir, R"({"version": 1, "colors": {"red": {}, "red": {}}})", t);  // duplicate key
  ASSERT_FALSE(d.empty());
  EXPECT_NE(d[0].message.find("duplicate"), std::string::npos) << d[0].message;
}

TEST(ColorTable, SelectExpandsNocolorAndRejectsUnknownNames) {
  ColorTable t;
  ASSERT_TRUE(load_color_table(kTable, t).empty());
  Diagnostics d;
  auto all = select_colors(t, {"red", "nocolor"}, "colors", d);
  EXPECT_TRUE(d.empty());
  ASSERT_EQ(all.size(), 13u);  // red once
  EXPECT_EQ(all[0].name, "red");
  EXPECT_EQ(all[1].name, "black");  // then the table in name order, red left out
  select_colors(t, {"red", "purple"}, "colors", d);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].pointer, "colors/1");
  EXPECT_NE(d[0].message.find(kTable), std::string::npos);
}

TEST(ColorTable, ThresholdRefusesBadTablesAndNamesAtConfigure) {
  ScratchDir dir;
  std::ofstream(dir / "bad.json") << R"({"version": 1, "colors": {"red": {"ncc": {"r": [0.9, 0.1], "g": [0, 1]}}}})";
  try {
    NodeHarness h(builtin_registry(), "color.threshold", {{"table", (dir / "bad.json").string()}});
    FAIL() << "configured with a bad table";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: /colors/red/ncc/r"), std::string::npos) << e.what();
  }
  try {
    NodeHarness h(builtin_registry(), "color.threshold",
                  {{"table", kTable}, {"colors", json::array({"red", "mauve"})}});
    FAIL() << "configured with an unknown colour";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("colors/1: \"mauve\" is not a colour of"), std::string::npos) << e.what();
  }
}

// `fovea validate` (load_and_validate) reads the table a color.threshold names, before any node
// exists: an error in the table has the table's file and pointer and names the node; an unknown
// colour is an error at the graph's parameter.
TEST(ColorTable, ValidationReportsBadTablesAndNamesBeforeAnyNodeIsBuilt) {
  ScratchDir dir;
  std::ofstream(dir / "bad.json")
      << R"({"version": 1, "colors": {"red": {"ncc": {"r": [0.7, 1], "g": [0, 0.2]}, "intensity": [60, 900]}}})";
  auto graph = [&](const std::string& params) {
    std::ofstream(dir / "g.json") << R"({"fovea": 1, "nodes": {
      "cam": {"type": "io.image_folder", "params": {"path": "."}},
      "seg": {"type": "color.threshold", "params": )" +
                                         params + R"(}},
      "edges": [["cam.image", "seg.image"]]})";
    return dir / "g.json";
  };
  const std::string table = R"("table": ")" + std::string(kTable) + "\"";
  LoadResult r = load_and_validate(graph(R"({"colors": ["red", "blue"], )" + table + "}"), builtin_registry());
  EXPECT_TRUE(r.ok()) << (r.errors.empty() ? "" : format(r.errors[0]));

  r = load_and_validate(graph(R"({"table": "bad.json"})"), builtin_registry());
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].file, (dir / "bad.json").string());
  EXPECT_EQ(r.errors[0].pointer, "/colors/red/intensity/1");
  EXPECT_NE(r.errors[0].message.find("used by color.threshold \"seg\" of "), std::string::npos) << r.errors[0].message;

  r = load_and_validate(graph(R"({"colors": ["red", "mauve"], )" + table + "}"), builtin_registry());
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].file, (dir / "g.json").string());
  EXPECT_EQ(r.errors[0].pointer, "/nodes/seg/params/colors/1");
  EXPECT_NE(r.errors[0].message.find("\"mauve\" is not a colour of"), std::string::npos) << r.errors[0].message;
}

TEST(ColorTable, DefaultTableIsFoundFromTheGraphsFolderUpwards) {
  // A graph in tests/golden/<case>/ finds graphs/models/colors.json three folders up.
  NodeHarness h(builtin_registry(), "color.threshold", {{"colors", json::array({"red"})}},
                std::filesystem::path(FOVEA_SOURCE_DIR) / "tests" / "golden" / "gray_morph");
  h.push("image", cv::Mat(2, 2, CV_8UC3, cv::Scalar(0, 0, 200)));
  ASSERT_TRUE(h.step()) << h.error();
  ASSERT_EQ(h.out<Masks>("masks")->size(), 1u);
  EXPECT_EQ(cv::countNonZero(h.out<Masks>("masks")->at(0).mask), 4);
}

}  // namespace
}  // namespace fovea::testing
