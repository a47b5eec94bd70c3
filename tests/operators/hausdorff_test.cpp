// track.hausdorff: the translation search against a brute-force reference, the model update of
// eq. 3 (points within delta only, masked), the roi search and person.lost / person.found.

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "operator_test_support.hpp"
#include "operators/track/hausdorff.hpp"

namespace fovea::testing {
namespace {

constexpr int kW = 200, kH = 160;

cv::Mat frame_of(const std::vector<cv::Point>& pts) {
  cv::Mat m(kH, kW, CV_8UC1, cv::Scalar(0));
  for (const auto& p : pts)
    if (p.x >= 0 && p.y >= 0 && p.x < kW && p.y < kH) m.at<uchar>(p) = 255;
  return m;
}

// A person-like outline: a head circle, a shoulder-to-hip body box and two arm lines.
std::vector<cv::Point> person_shape(cv::Point at) {
  cv::Mat m(kH, kW, CV_8UC1, cv::Scalar(0));
  cv::circle(m, at + cv::Point(0, -30), 10, 255, 1);
  cv::rectangle(m, cv::Rect(at.x - 18, at.y - 18, 36, 50), 255, 1);
  cv::line(m, at + cv::Point(-18, -16), at + cv::Point(-30, 20), 255, 1);
  cv::line(m, at + cv::Point(18, -16), at + cv::Point(26, 22), 255, 1);
  std::vector<cv::Point> pts;
  cv::findNonZero(m, pts);
  return pts;
}

// The definition by brute force: for every frame pixel the distance to the nearest image point
// (a loop over all of them, no distance transform), then the K-th ranked over the moved model.
std::vector<double> nearest_distance(const std::vector<cv::Point>& image) {
  std::vector<double> d(static_cast<size_t>(kW * kH), 1e9);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      for (const auto& q : image) {
        double& v = d[static_cast<size_t>(y * kW + x)];
        v = std::min(v, std::hypot(x - q.x, y - q.y));
      }
  return d;
}

double reference_hk(const std::vector<cv::Point>& model, const std::vector<double>& nearest, cv::Point g,
                    double fraction) {
  std::vector<double> d;
  for (const auto& p : model) d.push_back(nearest[static_cast<size_t>((p.y + g.y) * kW + p.x + g.x)]);
  std::sort(d.begin(), d.end());
  return d[ops::hausdorff_rank(model.size(), fraction) - 1];
}

// The frame of the known-translation test: the model moved by `g` with 20 % of its points gone
// and 400 clutter pixels.
std::vector<cv::Point> moved_with_clutter(const std::vector<cv::Point>& model, cv::Point g, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<cv::Point> kept = model;
  std::shuffle(kept.begin(), kept.end(), rng);
  kept.resize(model.size() - model.size() / 5);
  std::vector<cv::Point> out;
  std::uniform_int_distribution<int> x(0, kW - 1), y(0, kH - 1);
  for (auto p : kept) out.push_back(p + g);
  for (int i = 0; i < 400; ++i) out.emplace_back(x(rng), y(rng));
  // Deduplicate (several clutter pixels may fall on one): the image is a set.
  std::sort(out.begin(), out.end(), [](cv::Point a, cv::Point b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

const ops::TrackHausdorff& tracker(NodeHarness& h) { return dynamic_cast<const ops::TrackHausdorff&>(h.node()); }

json region_of(const std::vector<cv::Point>& pts, int grow = 2) {
  const cv::Rect r = cv::boundingRect(pts);
  return {r.x - grow, r.y - grow, r.width + 2 * grow, r.height + 2 * grow};
}

// Brute force over every translation of the window: the minimum h_K and every translation at it.
struct Reference {
  double best = 1e9;
  std::vector<cv::Point> at;
};
Reference reference_minimum(const std::vector<cv::Point>& model, const std::vector<cv::Point>& image, int search,
                            double fraction) {
  const auto nearest = nearest_distance(image);
  Reference r;
  for (const cv::Point g : ops::spiral_translations({0, 0}, search)) {
    const double h = reference_hk(model, nearest, g, fraction);
    if (h < r.best - 1e-9) r = {h, {g}};
    else if (h < r.best + 1e-9) r.at.push_back(g);
  }
  return r;
}

json track_two_frames(const std::vector<cv::Point>& model, const std::vector<cv::Point>& image, int search,
                      double fraction, Blobs* blobs = nullptr) {
  NodeHarness h(builtin_registry(), "track.hausdorff",
                {{"region", region_of(model)}, {"search", search}, {"fraction", fraction}, {"max_distance", 4}});
  h.push("edges", frame_of(model));
  EXPECT_TRUE(h.step()) << h.error();
  EXPECT_EQ(tracker(h).model().size(), model.size());
  h.push("edges", frame_of(image));
  EXPECT_TRUE(h.step()) << h.error();
  if (blobs) *blobs = *h.out<Blobs>("blobs");
  return h.out<JsonValue>("distance")->value;
}

TEST(TrackHausdorff, FindsTheKnownTranslationWithTheReferenceDistance) {
  const std::vector<cv::Point> model = person_shape({90, 80});
  const cv::Point truth(7, -3);
  const auto image = moved_with_clutter(model, truth, 7);
  constexpr int kSearch = 10;

  // K = 0.8 with 20 % of the points gone: the truth is the one translation at the minimum.
  const Reference ref = reference_minimum(model, image, kSearch, 0.8);
  ASSERT_EQ(ref.at, std::vector<cv::Point>{truth});
  Blobs blobs;
  json d = track_two_frames(model, image, kSearch, 0.8, &blobs);
  EXPECT_TRUE(d["found"].get<bool>());
  EXPECT_EQ(d["translation"], json::array({truth.x, truth.y}));
  EXPECT_NEAR(d["distance"].get<double>(), ref.best, 1e-9);
  ASSERT_EQ(blobs.size(), 1U);
  const cv::Rect r = cv::boundingRect(model) + truth;
  EXPECT_EQ(blobs[0].bbox, (std::array<int, 4>{r.x, r.y, r.width, r.height}));

  // K = 0.95 ranks missing points too: the minimum is a real distance (to the nearest kept
  // neighbour), still at the truth only.
  const Reference ref95 = reference_minimum(model, image, kSearch, 0.95);
  ASSERT_EQ(ref95.at, std::vector<cv::Point>{truth});
  ASSERT_GT(ref95.best, 0.5);
  d = track_two_frames(model, image, kSearch, 0.95);
  EXPECT_EQ(d["translation"], json::array({truth.x, truth.y}));
  EXPECT_NEAR(d["distance"].get<double>(), ref95.best, 1e-9);
}

TEST(TrackHausdorff, SearchEqualsBruteForceOnRandomSets) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> x(40, 160), y(40, 120);
  for (const double fraction : {0.5, 0.7, 1.0}) {
    std::vector<cv::Point> model, image;
    for (int i = 0; i < 40; ++i) model.emplace_back(x(rng), y(rng));
    for (int i = 0; i < 150; ++i) image.emplace_back(x(rng), y(rng));
    const auto translations = ops::spiral_translations({2, -1}, 6);
    const auto nearest = nearest_distance(image);
    double best = 1e9;
    for (const auto g : translations) best = std::min(best, reference_hk(model, nearest, g, fraction));
    const auto m = ops::best_translation(model, frame_of(image), translations, fraction, 30);
    ASSERT_TRUE(m.has_value()) << fraction;
    EXPECT_NEAR(m->distance, best, 1e-4) << fraction;
    EXPECT_NEAR(reference_hk(model, nearest, m->translation, fraction), best, 1e-4) << fraction;
    // Below the minimum nothing matches: the dilation test agrees with the distance transform.
    EXPECT_FALSE(ops::best_translation(model, frame_of(image), translations, fraction, best - 0.01).has_value());
  }
}

// A 60-pixel horizontal bar at y = 50 and a 30-pixel vertical one: the model.
std::vector<cv::Point> bars() {
  std::vector<cv::Point> pts;
  for (int x = 40; x < 100; ++x) pts.emplace_back(x, 50);
  for (int y = 51; y < 81; ++y) pts.emplace_back(40, y);
  return pts;
}

TEST(TrackHausdorff, ModelUpdateKeepsEdgePixelsWithinDeltaOnly) {
  const auto model = bars();
  NodeHarness h(builtin_registry(), "track.hausdorff", {{"region", region_of(model)}, {"delta", 2}});
  h.push("edges", frame_of(model));
  ASSERT_TRUE(h.step()) << h.error();
  auto next = model;
  for (int x = 45; x < 100; ++x) next.emplace_back(x, 52);  // 2 px from the bar: joins the model
  for (int x = 45; x < 100; ++x) next.emplace_back(x, 53);  // 3 px away: does not
  for (int x = 45; x < 60; ++x) next.emplace_back(x, 120);  // far away: does not
  h.push("edges", frame_of(next));
  ASSERT_TRUE(h.step()) << h.error();
  const auto& m = tracker(h).model();
  EXPECT_EQ(m.size(), model.size() + 55);
  EXPECT_EQ(std::count_if(m.begin(), m.end(), [](cv::Point p) { return p.y == 52 && p.x >= 45; }), 55);
  EXPECT_EQ(std::count_if(m.begin(), m.end(), [](cv::Point p) { return (p.y == 53 && p.x >= 45) || p.y == 120; }), 0);
}

TEST(TrackHausdorff, MaskedUpdateLeavesMaskedEdgesOut) {
  const auto model = bars();
  NodeHarness h(builtin_registry(), "track.hausdorff", {{"region", region_of(model)}, {"delta", 2}});
  h.push("edges", frame_of(model));
  ASSERT_TRUE(h.step()) << h.error();
  auto next = model;
  for (int x = 45; x < 100; ++x) next.emplace_back(x, 52);
  cv::Mat mask(kH, kW, CV_8UC1, cv::Scalar(255));
  mask(cv::Rect(70, 0, 130, kH)) = 0;  // the right half of the bars may not enter the model
  h.push("edges", frame_of(next));
  h.push("mask", mask);
  ASSERT_TRUE(h.step()) << h.error();
  const auto& m = tracker(h).model();
  EXPECT_EQ(std::count_if(m.begin(), m.end(), [](cv::Point p) { return p.x >= 70; }), 0);
  EXPECT_EQ(m.size(), 30U + 25U + 30U);  // bars at y 50 (x 40..69) and 52 (x 45..69), the vertical bar
  // The output blob is the matched model before the update.
  EXPECT_EQ(h.out<Blobs>("blobs")->at(0).size, static_cast<double>(model.size()));
}

TEST(TrackHausdorff, MaskedStartupModelKeepsOnlyThePerson) {
  // The startup region holds the bars and background clutter at x = 110; the mask (colour plus
  // head) says where the person is, so only the bars start the model.
  auto edges = bars();
  for (int y = 30; y < 90; y += 3) edges.emplace_back(110, y);
  NodeHarness h(builtin_registry(), "track.hausdorff", {{"region", {30, 20, 90, 80}}});
  cv::Mat mask(kH, kW, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(0, 0, 105, kH)) = 255;
  h.push("edges", frame_of(edges));
  h.push("mask", mask);
  ASSERT_TRUE(h.step()) << h.error();
  const auto& m = tracker(h).model();
  EXPECT_EQ(m.size(), bars().size());
  EXPECT_EQ(std::count_if(m.begin(), m.end(), [](cv::Point p) { return p.x >= 105; }), 0);
}

TEST(TrackHausdorff, RoiSearchesWhereTheWindowCannotReach) {
  const auto model = bars();
  auto far = model;
  for (auto& p : far) p += cv::Point(60, 20);
  for (const bool with_roi : {false, true}) {
    NodeHarness h(builtin_registry(), "track.hausdorff", {{"region", region_of(model)}, {"search", 5}});
    h.push("edges", frame_of(model));
    ASSERT_TRUE(h.step()) << h.error();
    if (with_roi) {
      Blob b;
      b.bbox = {120, 60, 40, 50};
      h.push("roi", Blobs{b});
    }
    h.push("edges", frame_of(far));
    ASSERT_TRUE(h.step()) << h.error();
    const json& d = h.out<JsonValue>("distance")->value;
    EXPECT_EQ(d["found"].get<bool>(), with_roi);
    if (with_roi) {
      EXPECT_EQ(d["translation"], json::array({60, 20}));
    }
  }
}

TEST(TrackHausdorff, LostAfterMoreThanFiveFramesThenFound) {
  const auto model = bars();
  NodeHarness h(builtin_registry(), "track.hausdorff", {{"region", region_of(model)}});
  h.push("edges", frame_of(model));
  ASSERT_TRUE(h.step()) << h.error();
  const cv::Mat empty(kH, kW, CV_8UC1, cv::Scalar(0));
  for (int i = 1; i <= 7; ++i) {
    h.push("edges", empty.clone());
    ASSERT_TRUE(h.step()) << h.error();
    EXPECT_TRUE(h.out<Blobs>("blobs")->empty());
    const bool lost_now = !h.events().empty() && h.events()[0].name == "person.lost";
    EXPECT_EQ(lost_now, i == 6) << "frame " << i;
  }
  h.push("edges", frame_of(model));
  ASSERT_TRUE(h.step()) << h.error();
  ASSERT_EQ(h.events().size(), 1U);
  EXPECT_EQ(h.events()[0].name, "person.found");
  EXPECT_EQ(h.all_events().size(), 2U);
}

TEST(TrackHausdorff, RegionInputReinitialisesAndBadParamsAreErrors) {
  const auto model = bars();
  NodeHarness h(builtin_registry(), "track.hausdorff");
  h.push("edges", frame_of(model));
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_TRUE(h.out<Blobs>("blobs")->empty());  // no region yet: nothing to track
  Blob b;
  b.bbox = {30, 40, 80, 50};
  h.push("region", Blobs{b});
  h.push("edges", frame_of(model));
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_EQ(tracker(h).model().size(), model.size());
  EXPECT_ANY_THROW(NodeHarness(builtin_registry(), "track.hausdorff", {{"region", json::array({1, 2, 3})}}));
  EXPECT_ANY_THROW(NodeHarness(builtin_registry(), "track.hausdorff", {{"region", json::array({1, 2, 0, 5})}}));
}

}  // namespace
}  // namespace fovea::testing

namespace fovea::testing {
namespace {

TEST(TrackHausdorff, BoxRegionReportsTheStartupBoxMovedAlong) {
  // The model is the outline; box = region reports the startup region (larger than the outline)
  // moved by the match's translation, centred.
  const std::vector<cv::Point> model = person_shape({90, 80});
  const cv::Point truth(7, -3);
  const cv::Rect start(50, 30, 80, 100);
  NodeHarness h(builtin_registry(), "track.hausdorff",
                {{"region", {start.x, start.y, start.width, start.height}}, {"box", "region"}, {"search", 10}});
  h.push("edges", frame_of(model));
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_EQ(h.out<Blobs>("blobs")->at(0).bbox, (std::array<int, 4>{50, 30, 80, 100}));
  auto moved = model;
  for (auto& p : moved) p += truth;
  h.push("edges", frame_of(moved));
  ASSERT_TRUE(h.step()) << h.error();
  const Blob& b = h.out<Blobs>("blobs")->at(0);
  EXPECT_EQ(b.bbox, (std::array<int, 4>{57, 27, 80, 100}));
  EXPECT_DOUBLE_EQ(b.centroid[0], 57 + 79 / 2.0);
  EXPECT_DOUBLE_EQ(b.centroid[1], 27 + 99 / 2.0);
}

}  // namespace
}  // namespace fovea::testing
