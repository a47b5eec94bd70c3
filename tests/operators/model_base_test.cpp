// The object model base: the shipped base loads, bounds interpolate over tilt, features decide,
// and every malformed base or object list is an error naming the file and the JSON pointer.

#include <algorithm>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "engine/graph.hpp"
#include "object_test_support.hpp"
#include "operators/classify/model_base.hpp"

namespace fovea::testing {
namespace {

Diagnostics read(const json& doc, ModelBase& base) { return read_model_base(doc, "objects.json", base); }

// The problems of a base, as "pointer: message" lines.
std::vector<std::string> problems(const json& doc) {
  ModelBase base;
  std::vector<std::string> out;
  for (const auto& d : read(doc, base)) {
    EXPECT_EQ(d.file, "objects.json");
    out.push_back(d.pointer + ": " + d.message);
  }
  return out;
}

bool mentions(const std::vector<std::string>& lines, const std::string& pointer) {
  for (const auto& l : lines)
    if (l.rfind(pointer + ":", 0) == 0) return true;
  return false;
}

TEST(ModelBase, TheShippedBaseLoadsWithEveryTypeOfThePaper) {
  ModelBase base;
  Diagnostics d = load_model_base(FOVEA_SOURCE_DIR "/graphs/models/objects.json", base);
  for (const auto& e : d) ADD_FAILURE() << format(e);
  for (const char* type :
       {"bottle", "ball", "trashcan", "cylinder", "balloon", "block", "door", "doorplate", "palette", "table"}) {
    const ObjectModel* m = base.find(type);
    ASSERT_NE(m, nullptr) << type;
    EXPECT_FALSE(m->features.empty()) << type;
    EXPECT_GT(m->radius.value_or(0), 0) << type;
  }
  EXPECT_EQ(base.colors.size(), 13u);
  EXPECT_TRUE(base.knows_color("lightorange"));
  EXPECT_TRUE(base.knows_color(kNoColor));
}

// The silhouette of a simulator object seen from tilt -0.35 (about 3.5 m away): pixels from its
// visible area at that range (540 px focal length), the shape from its outline.
// Solid objects' outlines are convex (solidity ≈ 0.97, notch ≈ 0.02), a bottle's neck makes it less.
Blob silhouette(const std::string& color, double realsize, int w, int h, double fill, double theta = 0,
                double solidity = 0.97, double notch = 0.02, double side_cover = 0) {
  const double px_per_m2 = (540 / 3.7) * (540 / 3.7);
  Blob b =
      make_blob(color, realsize * px_per_m2, std::max(w, h) / static_cast<double>(std::min(w, h)), {300, 200, w, h});
  b.realsize = realsize;
  b.fill = fill;
  b.theta = theta;
  b.solidity = solidity;
  b.notch = notch;
  b.side_cover = side_cover;
  return b;
}

TEST(ModelBase, TheShippedBaseNamesEachSimulatorObjectOnce) {
  ModelBase base;
  ASSERT_TRUE(load_model_base(FOVEA_SOURCE_DIR "/graphs/models/objects.json", base).empty());
  const double up = std::numbers::pi / 2;
  const std::vector<std::pair<std::string, Blob>> seen{
      {"ball", silhouette("red", 0.035, 32, 32, 1.27)},                      // 0.21 m ball
      {"bottle", silhouette("green", 0.019, 12, 44, 1.25, up, 0.85, 0.17)},  // 0.08 x 0.3 m, its neck
      {"trashcan", silhouette("blue", 0.22, 51, 90, 1.1, up)},               // 0.35 x 0.6 m, rim darker
      {"cylinder", silhouette("yellow", 0.13, 36, 78, 1.08, up)},            // 0.25 x 0.5 m
      {"block", silhouette("green", 0.1, 50, 52, 1.1)},                      // 0.3 m cube
      {"palette", silhouette("brown", 0.5, 180, 60, 1.15)},                  // 1.2 x 0.8 x 0.15 m
      {"table", silhouette("brown", 0.3, 200, 80, 2.5)},                     // top and legs
  };
  for (const auto& [type, blob] : seen) {
    std::vector<std::string> fits;
    for (const auto& [name, model] : base.models)
      if (model.has_color(blob.color) && model.fits(blob, -0.35)) fits.push_back(name);
    EXPECT_EQ(fits, std::vector<std::string>{type}) << type;
  }
}

TEST(ModelBase, TwoObjectsInOneBlobAreNoObject) {
  ModelBase base;
  ASSERT_TRUE(load_model_base(FOVEA_SOURCE_DIR "/graphs/models/objects.json", base).empty());
  const double up = std::numbers::pi / 2;
  // A trashcan's outline, but with the notches of two overlapping cylinders (solidity 0.9), and
  // one without solidity (not from blob.extract): the restrictive classifier names neither.
  for (const std::optional<double> solidity : {std::optional<double>(0.9), std::optional<double>()}) {
    Blob b = silhouette("blue", 0.22, 51, 90, 1.1, up);
    b.solidity = solidity;
    for (const auto& [name, model] : base.models)
      EXPECT_FALSE(model.has_color(b.color) && model.fits(b, -0.35)) << name;
  }
  // A round blob of a large yellow size, solid (0.95) but notched where a trashcan's top meets a
  // cylinder's side behind it (tuning seed 2000039): without the notch it is a balloon.
  Blob round = silhouette("yellow", 0.33, 148, 171, 1.24, -1.08, 0.95);
  const auto names = [&] {
    std::vector<std::string> fits;
    for (const auto& [name, model] : base.models)
      if (model.has_color(round.color) && model.fits(round, -0.35)) fits.push_back(name);
    return fits;
  };
  EXPECT_EQ(names(), std::vector<std::string>{"balloon"});
  round.notch = 0.2;
  EXPECT_EQ(names(), std::vector<std::string>{});
}

// The shipped base's bottle, for the slivers below.
const ObjectModel& shipped_bottle() {
  static const ModelBase base = [] {
    ModelBase b;
    EXPECT_TRUE(load_model_base(FOVEA_SOURCE_DIR "/graphs/models/objects.json", b).empty());
    return b;
  }();
  const ObjectModel* bottle = base.find("bottle");
  if (bottle == nullptr) throw std::runtime_error("the shipped model base has no bottle");
  return *bottle;
}

// A ball or a block mostly behind a nearer object leaves a sliver of a bottle's size and
// elongation; what it lacks is the bottle's neck, a notch of at least 0.1 (docs/object-models.md).
TEST(ModelBase, ASliverWithoutANeckIsNoBottle) {
  const double up = std::numbers::pi / 2;
  EXPECT_TRUE(shipped_bottle().fits(silhouette("green", 0.019, 12, 44, 1.25, up, 0.85, 0.17), -0.52));
  EXPECT_FALSE(shipped_bottle().fits(silhouette("green", 0.012, 20, 53, 1.72, up, 0.905, 0.07), -0.52));
}

// A ball mostly behind a trashcan's rim keeps a notch from the rim's outline (tuning seed 2000147):
// what gives it away is its side, the nearer trashcan's outline (blob.extract's side_cover).
TEST(ModelBase, ASliverBesideANearerObjectIsNoBottle) {
  const double up = std::numbers::pi / 2;
  const ObjectModel& bottle = shipped_bottle();
  EXPECT_TRUE(bottle.fits(silhouette("red", 0.016, 20, 55, 1.76, up, 0.84, 0.15, 0.0), -0.52));
  EXPECT_FALSE(bottle.fits(silhouette("red", 0.016, 20, 55, 1.76, up, 0.84, 0.15, 0.9), -0.52));
  Blob unknown = silhouette("red", 0.016, 20, 55, 1.76, up, 0.84, 0.15);
  unknown.side_cover.reset();
  EXPECT_FALSE(bottle.fits(unknown, -0.52)) << "restrictive: a feature it cannot check fails";
}

TEST(ModelBase, BoundsInterpolateLinearlyOverTiltAndClampOutside) {
  ModelBase base;
  ASSERT_TRUE(read(test_model_base(), base).empty());
  const BoundsTable& size = base.find("ball")->features.at(Feature::size);
  Interval halfway = size.at(-0.4);
  EXPECT_DOUBLE_EQ(halfway.min, 200);
  EXPECT_DOUBLE_EQ(halfway.max, 1500);
  Interval quarter = size.at(-0.5);
  EXPECT_DOUBLE_EQ(quarter.min, 150);
  EXPECT_DOUBLE_EQ(quarter.max, 1250);
  EXPECT_DOUBLE_EQ(size.at(-1.0).max, 1000);  // below the table: the first row
  EXPECT_DOUBLE_EQ(size.at(0.3).min, 300);    // above: the last row
}

TEST(ModelBase, AModelFitsOnlyWhenEveryFeatureIsInside) {
  ModelBase base;
  ASSERT_TRUE(read(test_model_base(), base).empty());
  const ObjectModel& ball = *base.find("ball");
  EXPECT_TRUE(ball.fits(make_blob("red", 1400, 1.1), -0.4));
  EXPECT_FALSE(ball.fits(make_blob("red", 1600, 1.1), -0.4));   // size above 1500
  EXPECT_TRUE(ball.fits(make_blob("red", 1600, 1.1), -0.2));    // but inside 2000 further away
  EXPECT_FALSE(ball.fits(make_blob("red", 1400, 1.35), -0.4));  // eccentricity alone fails it
  EXPECT_TRUE(ball.has_color("green"));
  EXPECT_FALSE(base.find("balloon")->has_color("green"));
}

TEST(ModelBase, AMissingFeatureFailsAndThetaIsAnAxis) {
  json doc = test_model_base();
  doc["types"]["bottle"] = {{"colors", json::array({"green", "blue"})},
                            {"features",
                             {{"realsize", {{{"tilt", 0}, {"min", 0.01}, {"max", 0.03}}}},
                              {"theta", {{{"tilt", 0}, {"min", 1.2}, {"max", 1.94}}}}}}};
  ModelBase base;
  ASSERT_TRUE(read(doc, base).empty());
  const ObjectModel& bottle = *base.find("bottle");
  Blob b = make_blob("green", 300, 3);
  b.theta = std::numbers::pi / 2;
  EXPECT_FALSE(bottle.fits(b, 0)) << "no realsize (no pose): restrictive, not passed";
  b.realsize = 0.02;
  EXPECT_TRUE(bottle.fits(b, 0));
  b.theta = -1.5;  // the same upright axis, pointing the other way
  EXPECT_TRUE(bottle.fits(b, 0));
  b.theta = 0.1;  // lying
  EXPECT_FALSE(bottle.fits(b, 0));
}

TEST(ModelBase, MalformedBasesNameTheJsonPointer) {
  json doc = test_model_base();
  doc["types"]["ball"]["featurs"] = json::object();
  EXPECT_TRUE(mentions(problems(doc), "/types/ball/featurs"));

  doc = test_model_base();
  doc["types"]["ball"]["features"]["size"][1]["min"] = 2500;  // above its max 2000
  EXPECT_TRUE(mentions(problems(doc), "/types/ball/features/size/1/min"));

  doc = test_model_base();
  doc["types"]["ball"]["features"]["size"][1]["tilt"] = -0.7;  // before the row above it
  EXPECT_TRUE(mentions(problems(doc), "/types/ball/features/size/1/tilt"));

  doc = test_model_base();
  doc["types"]["ball"]["features"]["weight"] = json::array();
  EXPECT_TRUE(mentions(problems(doc), "/types/ball/features/weight"));

  doc = test_model_base();
  doc["types"]["ball"]["colors"][1] = "mauve";
  EXPECT_TRUE(mentions(problems(doc), "/types/ball/colors/1"));

  doc = test_model_base();
  doc["types"]["ball"]["features"] = json::object();
  EXPECT_TRUE(mentions(problems(doc), "/types/ball/features"));

  doc = test_model_base();
  doc["types"]["notype"] = doc["types"]["ball"];
  EXPECT_TRUE(mentions(problems(doc), "/types/notype"));

  doc = test_model_base();
  doc.erase("fovea_objects");
  EXPECT_TRUE(mentions(problems(doc), "/fovea_objects"));

  EXPECT_TRUE(problems(test_model_base()).empty());
}

TEST(ModelBase, AFileWithADuplicateKeyOrBadSyntaxIsAnErrorAtItsPlace) {
  ScratchDir dir;
  ModelBase base;
  auto dup =
      write_file(dir / "dup.json", R"({"fovea_objects": 1, "colors": ["red"], "colors": ["blue"], "types": {}})");
  Diagnostics d = load_model_base(dup, base);
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d[0].file, dup.string());
  EXPECT_EQ(d[0].pointer, "/colors");

  auto bad = write_file(dir / "bad.json", "{\"fovea_objects\": 1,\n \"types\": {\"ball\": }}");
  d = load_model_base(bad, base);
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d[0].line, 2);
  EXPECT_THROW(load_model_base_or_throw(bad), ConfigError);
  EXPECT_THROW(load_model_base_or_throw(dir / "missing.json"), ConfigError);
}

// `fovea validate` (load_and_validate) reads the model base a node names, before any node exists:
// a malformed base is an error in the base's file at its pointer, naming the node; an object list
// the base does not have is an error under the node's parameters.
TEST(ModelBase, ValidationReportsAMalformedBaseOrListBeforeAnyNodeIsBuilt) {
  ScratchDir dir;
  auto bad = write_file(
      dir / "bad.json",
      R"({"fovea_objects": 1, "colors": ["red"], "types": {"ball": {"colors": ["mauve"], "features": {}}}})");
  auto graph = [&](const std::string& models, const std::string& objects) {
    return write_file(dir / "g.json", R"({"fovea": 1, "nodes": {
      "cam": {"type": "io.image_folder", "params": {"path": "."}},
      "seg": {"type": "color.threshold", "params": {"colors": ["red"], "table": ")" FOVEA_SOURCE_DIR
                                      R"(/graphs/models/colors.json"}},
      "blobs": {"type": "blob.extract"},
      "cls": {"type": "classify.objects", "params": {"models": ")" +
                                          models + R"(", "objects": )" + objects + R"(}},
      "db": {"type": "objects.database", "params": {"models": ")" +
                                          models + R"("}}},
      "edges": [["cam.image", "seg.image"], ["seg.masks", "blobs.masks"], ["blobs.blobs", "cls.blobs"],
                ["cls.objects", "db.objects"]]})");
  };
  const std::string shipped = FOVEA_SOURCE_DIR "/graphs/models/objects.json";
  LoadResult r = load_and_validate(graph(shipped, R"([{"type": "ball", "color": "red"}])"), builtin_registry());
  EXPECT_TRUE(r.ok()) << (r.errors.empty() ? "" : format(r.errors[0]));

  r = load_and_validate(graph(bad.string(), "[]"), builtin_registry());
  // The classifier's base and the database's: the same problems twice, each naming its node.
  ASSERT_FALSE(r.errors.empty());
  ASSERT_EQ(r.errors.size() % 2, 0u) << format(r.errors[0]);
  for (const auto& e : r.errors) EXPECT_EQ(e.file, bad.string()) << format(e);
  EXPECT_TRUE(std::any_of(r.errors.begin(), r.errors.end(),
                          [](const Diagnostic& e) { return e.pointer == "/types/ball/colors/0"; }));
  EXPECT_NE(r.errors[0].message.find("used by classify.objects \"cls\" of "), std::string::npos) << r.errors[0].message;

  r = load_and_validate(graph(shipped, R"([{"type": "spaceship"}])"), builtin_registry());
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].file, (dir / "g.json").string());
  EXPECT_EQ(r.errors[0].pointer.rfind("/nodes/cls/params/objects/0", 0), 0u) << r.errors[0].pointer;
}

TEST(ModelBase, ObjectListsAreCheckedAgainstTheBase) {
  ModelBase base;
  ASSERT_TRUE(read(test_model_base(), base).empty());
  Diagnostics errors;
  auto list = read_object_list(json::parse(R"([{"type": "ball", "color": "red"}, {"color": "yellow"},
                                               {"type": "notype", "color": "nocolor"}])"),
                               base, "/p", errors);
  EXPECT_TRUE(errors.empty());
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[1].type, kNoType);
  EXPECT_TRUE(list[1].matches("trashcan", "yellow"));
  EXPECT_FALSE(list[1].matches("trashcan", "blue"));

  auto pointers = [&](const char* text) {
    Diagnostics e;
    read_object_list(json::parse(text), base, "/p", e);
    std::vector<std::string> out;
    for (const auto& d : e) out.push_back(d.pointer);
    return out;
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(pointers(R"([{"type": "ball"}, {"type": "teapot"}])"), V{"/p/1/type"});
  EXPECT_EQ(pointers(R"([{"type": "ball", "color": "mauve"}])"), V{"/p/0/color"});
  EXPECT_EQ(pointers(R"([{"type": "balloon", "color": "blue"}])"), V{"/p/0/color"});  // never blue
  EXPECT_EQ(pointers(R"([{"type": "ball", "colour": "red"}])"), V{"/p/0/colour"});
  EXPECT_EQ(pointers(R"({"type": "ball"})"), V{"/p"});
}

}  // namespace
}  // namespace fovea::testing
