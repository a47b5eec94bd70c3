// track.color_blob: the largest blob's centre of gravity, person.lost after exactly six missed
// frames (more than lost_frames = 5) and person.found on re-detection, mean-shift on a probability
// image that keeps its target beside a larger distractor, the constant-velocity prediction, and the
// appearance identity test that refuses a second person of the same colour mass, and the anchor
// (a contour's match) that moves the track. The re-detection after person.lost:
// color_blob_redetect_track_test.cpp.

#include <cmath>

#include "color_blob_test_support.hpp"
#include "operators/track/appearance.hpp"

namespace fovea::testing {
namespace {

cv::Mat mask_with(std::initializer_list<cv::Rect> rects, cv::Size size = {160, 120}) {
  cv::Mat m(size, CV_8UC1, cv::Scalar(0));
  for (const auto& r : rects) m(r) = 255;
  return m;
}

NodeHarness tracker(json params = json::object()) {
  return NodeHarness(builtin_registry(), "track.color_blob", std::move(params));
}

const Blobs& blobs_of(NodeHarness& h) {
  static const Blobs none;
  const Blobs* b = h.out<Blobs>("blobs");
  EXPECT_NE(b, nullptr);
  return b ? *b : none;
}

// Steps once with a mask; returns the person's centroid x (or -1 without one).
double step_mask(NodeHarness& h, const cv::Mat& mask) {
  h.push("masks", Masks{{"person", mask}});
  EXPECT_TRUE(h.step()) << h.error();
  const Blobs& b = blobs_of(h);
  return b.empty() ? -1 : b[0].centroid[0];
}

TEST(ColorBlobTracker, LargestBlobsCentreOfGravity) {
  NodeHarness h = tracker();
  h.push("masks", Masks{{"person", mask_with({{10, 10, 20, 20}, {50, 40, 30, 40}})}});
  ASSERT_TRUE(h.step()) << h.error();
  const Blobs& b = blobs_of(h);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_DOUBLE_EQ(b[0].centroid[0], 64.5);
  EXPECT_DOUBLE_EQ(b[0].centroid[1], 59.5);
  EXPECT_EQ(b[0].bbox, (std::array<int, 4>{50, 40, 30, 40}));
  EXPECT_DOUBLE_EQ(b[0].size, 1200);
  EXPECT_NEAR(b[0].eccentricity, std::sqrt((40.0 * 40 - 1) / (30.0 * 30 - 1)), 1e-9);  // discrete second moments
  EXPECT_DOUBLE_EQ(b[0].fill, 1.0);
  EXPECT_EQ(b[0].color, "person");
  EXPECT_TRUE(h.events().empty());  // the first detection is no re-detection
}

TEST(ColorBlobTracker, LostAfterSixMissedFramesAndFoundAgain) {
  NodeHarness h = tracker({{"min_pixels", 50}});
  EXPECT_GT(step_mask(h, mask_with({{40, 40, 20, 20}})), 0);
  const cv::Mat specks = mask_with({{5, 5, 5, 5}});  // 25 pixels: below min_pixels, a miss
  for (int miss = 1; miss <= 5; ++miss) {
    EXPECT_EQ(step_mask(h, specks), -1);
    EXPECT_TRUE(h.events().empty()) << "miss " << miss;
  }
  EXPECT_EQ(step_mask(h, specks), -1);  // the sixth miss in a row: more than five
  ASSERT_EQ(h.events().size(), 1u);
  EXPECT_EQ(h.events()[0].name, "person.lost");
  EXPECT_EQ(h.events()[0].payload["missed"], 6);
  EXPECT_DOUBLE_EQ(h.events()[0].payload["x"].get<double>(), 49.5);
  EXPECT_EQ(step_mask(h, specks), -1);
  EXPECT_TRUE(h.events().empty());  // reported once
  EXPECT_DOUBLE_EQ(step_mask(h, mask_with({{100, 60, 20, 20}})), 109.5);
  ASSERT_EQ(h.events().size(), 1u);
  EXPECT_EQ(h.events()[0].name, "person.found");
  EXPECT_EQ(h.events()[0].payload["missed"], 7);
  EXPECT_GT(step_mask(h, mask_with({{100, 60, 20, 20}})), 0);
  EXPECT_TRUE(h.events().empty());
}

TEST(ColorBlobTracker, FiveMissesAreNotALoss) {
  NodeHarness h = tracker();
  step_mask(h, mask_with({{40, 40, 20, 20}}));
  const cv::Mat empty = mask_with({});
  for (int round = 0; round < 3; ++round) {
    for (int miss = 0; miss < 5; ++miss) step_mask(h, empty);
    EXPECT_GT(step_mask(h, mask_with({{40, 40, 20, 20}})), 0);
  }
  EXPECT_TRUE(h.all_events().empty());
}

TEST(ColorBlobTracker, PicksTheNamedMask) {
  NodeHarness h = tracker({{"mask", "shirt"}});
  h.push("masks", Masks{{"other", mask_with({{0, 0, 50, 50}})}, {"shirt", mask_with({{100, 50, 20, 20}})}});
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_DOUBLE_EQ(blobs_of(h).at(0).centroid[0], 109.5);
  h.push("masks", Masks{{"other", mask_with({})}});
  EXPECT_FALSE(h.step());
  EXPECT_NE(h.error().find("no mask named \"shirt\""), std::string::npos) << h.error();
}

// A probability image: a soft square target (255 in the middle, 128 at its rim) and, optionally,
// a larger uniform distractor.
TEST(ColorBlobTracker, MeanShiftFollowsTheTargetBesideALargerDistractor) {
  NodeHarness h = tracker();
  cv::Point target(40, 60);
  cv::Point2d at = step_prob(h, probability(target, false));  // startup: only the person
  EXPECT_NEAR(at.x, 39.5, 0.01);                              // centre of the even-sized squares
  EXPECT_NEAR(at.y, 59.5, 0.01);
  for (int i = 0; i < 8; ++i) {
    target += cv::Point(8, 3);  // within the search window of the last position
    at = step_prob(h, probability(target, true));
    EXPECT_NEAR(at.x, target.x - 0.5, 0.01) << "frame " << i;
    EXPECT_NEAR(at.y, target.y - 0.5, 0.01) << "frame " << i;
  }
  const Blobs& b = blobs_of(h);
  EXPECT_EQ(b.at(0).bbox, (std::array<int, 4>{target.x - 12, target.y - 12, 24, 24}));
  EXPECT_DOUBLE_EQ(b.at(0).size, 24 * 24);
}

TEST(ColorBlobTracker, ConstantVelocityKeepsAFastPerson) {
  // 12 px, then 26 px per frame with a window of 1.1 × 24 px: the window at the last position
  // misses the person; predicted from the last two positions it does not.
  for (const char* motion : {"none", "constant_velocity"}) {
    NodeHarness h = tracker({{"window", 1.1}, {"motion", motion}});
    int found = 0;
    for (int x : {20, 32, 58, 84, 110, 136}) found += step_prob(h, probability({x, 60}, false)).x > 0;
    if (std::string(motion) == "none") EXPECT_LT(found, 6) << motion;
    else EXPECT_EQ(found, 6) << motion;
  }
}

}  // namespace
}  // namespace fovea::testing

namespace fovea::testing {
namespace {

TEST(ColorBlobTracker, StartupRegionPicksThePersonBesideALargerRegion) {
  // The first frame holds the person and a larger region of the same colour; without a startup
  // region the whole-image search takes the larger one, with it the person.
  const cv::Mat p = probability({40, 60}, true);
  NodeHarness whole = tracker();
  EXPECT_GT(step_prob(whole, p).x, 100);
  NodeHarness started = tracker({{"region", {28, 48, 24, 24}}});
  const cv::Point2d at = step_prob(started, p);
  EXPECT_NEAR(at.x, 39.5, 0.01);
  EXPECT_NEAR(at.y, 59.5, 0.01);
  EXPECT_NEAR(step_prob(started, p).x, 39.5, 0.01);  // and keeps it
  EXPECT_THROW(tracker({{"region", {1, 2, 3}}}), std::exception);
}

TEST(ColorBlobTracker, RegionSizeKeepsTheBoxWhereSupportGrowsIt) {
  // The target sits on a same-colour band: the support's box grows with the band, the region's
  // size (size = region) stays the startup box's, centred on the target.
  cv::Mat p = probability({60, 60}, false);
  p(cv::Rect(0, 56, 200, 8)) = 128;
  NodeHarness support = tracker({{"region", {48, 48, 24, 24}}});
  NodeHarness fixed = tracker({{"region", {48, 48, 24, 24}}, {"size", "region"}});
  for (int i = 0; i < 4; ++i) {
    step_prob(support, p);
    step_prob(fixed, p);
  }
  EXPECT_GT(blobs_of(support).at(0).bbox[2], 30);
  EXPECT_EQ(blobs_of(fixed).at(0).bbox[2], 24);
  EXPECT_EQ(blobs_of(fixed).at(0).bbox[3], 24);
  EXPECT_NEAR(blobs_of(fixed).at(0).centroid[0], 59.5, 1.0);
  EXPECT_THROW(tracker({{"size", "region"}}), std::exception);  // region size without a region
}

TEST(ColorBlobTracker, OcclusionCoastsAndThePersonBoxMovesAlong) {
  // The target moves 6 px per frame; in frames 4 and 5 a weak occluder covers it (mass 1/4 of
  // the mean): with occlusion 0.5 those are misses, the person output coasts on the prediction,
  // and the track continues on the target.
  NodeHarness h = tracker({{"region", {28, 48, 24, 24}},
                           {"size", "region"},
                           {"motion", "constant_velocity"},
                           {"occlusion", 0.5},
                           {"person", {20, 30, 40, 80}}});
  for (int i = 0; i < 8; ++i) {
    const int x = 40 + 6 * i;
    cv::Mat p = probability({x, 60}, false);
    if (i == 4 || i == 5) p(cv::Rect(x - 12, 48, 24, 24)) = 40;
    step_prob(h, p);
    const Blobs& person = *h.out<Blobs>("person");
    ASSERT_EQ(person.size(), 1u) << "frame " << i;
    EXPECT_EQ(blobs_of(h).empty(), i == 4 || i == 5) << "frame " << i;
    // The person box: the startup box moved as the target moved (x 40 → x), predicted or seen.
    EXPECT_NEAR(person[0].bbox[0], 20 + 6 * i, 1) << "frame " << i;
    EXPECT_EQ(person[0].bbox[2], 40);
    EXPECT_EQ(person[0].bbox[3], 80);
  }
  NodeHarness plain = tracker({{"region", {28, 48, 24, 24}}});
  step_prob(plain, probability({40, 60}, false));
  EXPECT_TRUE(plain.out<Blobs>("person")->empty());  // no person box set
}

TEST(ColorBlobTracker, AnchorMovesTheTrackToTheContoursMatch) {
  // Two persons of one colour 60 px apart (beyond the search window of 1.5 × 24 px). The track
  // is on A (x 40). An anchor person box on B (what the contour matched) moves the last detection
  // there, so the next mean-shift starts on B; without the anchor, with an empty one (no contour
  // match), or after a missed frame, the track stays on A.
  const json params = {{"region", {28, 48, 24, 24}}, {"size", "region"}, {"person", {20, 30, 40, 80}}};
  cv::Mat two = probability({40, 60}, false);
  probability({100, 60}, false)(cv::Rect(88, 48, 24, 24)).copyTo(two(cv::Rect(88, 48, 24, 24)));
  Blob person_on_b;
  person_on_b.bbox = {80, 30, 40, 80};  // the person box with its torso on B (x 100)
  const Blobs on_b{person_on_b};
  for (const int setting : {0, 1, 2, 3}) {  // anchor on B / none / empty / after a miss
    SCOPED_TRACE("setting " + std::to_string(setting));
    NodeHarness h = tracker(params);
    EXPECT_NEAR(step_prob(h, probability({40, 60}, false)).x, 39.5, 0.5);
    if (setting == 3) {
      EXPECT_EQ(step_prob(h, cv::Mat(120, 200, CV_8UC1, cv::Scalar(0))).x, -1);
    }
    if (setting == 0 || setting == 3) h.push("anchor", on_b);
    if (setting == 2) h.push("anchor", Blobs{});
    const double x = step_prob(h, two).x;
    EXPECT_NEAR(x, setting == 0 ? 99.5 : 39.5, 0.5);
    if (setting == 0) {
      EXPECT_NEAR(h.out<Blobs>("person")->at(0).bbox[0], 80, 1);
    }
  }
  NodeHarness no_person = tracker({{"region", {28, 48, 24, 24}}, {"size", "region"}});
  step_prob(no_person, probability({40, 60}, false));
  no_person.push("anchor", on_b);
  no_person.push("image", two);
  EXPECT_FALSE(no_person.step());  // an anchor is a person box: it needs `person`
}

}  // namespace
}  // namespace fovea::testing

namespace fovea::testing {
namespace {

// The identity scene: person A (a blue shirt) stands at x 50; in frames 5–7 an occluder the
// colour model does not know hides it, while person B stands 28 px to its right; from frame 8 on
// both are seen. B lights the probability image as much as A does (its jacket's colour is in the
// model), but B's box is half blue, half black. Returns the frame and its probability image.
struct IdentityScene {
  static constexpr int kA = 50, kB = 78, kY = 60, kHalf = 12;
  cv::Mat frame, prob;
};

IdentityScene identity_scene(int i) {
  IdentityScene s;
  s.frame = background();
  s.prob = cv::Mat(s.frame.size(), CV_8UC1, cv::Scalar(0));
  const cv::Rect a(IdentityScene::kA - IdentityScene::kHalf, IdentityScene::kY - IdentityScene::kHalf, 24, 24);
  const cv::Rect b(IdentityScene::kB - IdentityScene::kHalf, IdentityScene::kY - IdentityScene::kHalf, 24, 24);
  const bool hidden = i >= 5 && i <= 7, b_there = i >= 5;
  if (!hidden) {
    paint_shirt(s.frame, a, cv::Scalar(170, 70, 40), cv::Scalar(-1), 20 + i);
    s.prob(a) = i < 5 ? 180 + 5 * i : 200;  // the mass grows at first: clearly seen frames
  }
  if (b_there) {
    paint_shirt(s.frame, b, cv::Scalar(170, 70, 40), cv::Scalar(20, 20, 25), 40 + i);
    s.prob(b) = 190;
  }
  return s;
}

TEST(ColorBlobTracker, IdentityCoastsPastASecondPersonOfTheSameMass) {
  // Without the identity test the window slides onto B while A is hidden (B's mass passes the
  // occlusion test) and stays there; with it (the ratio yardstick, or the sampling one) B's
  // appearance is refused, the window waits where A was, and A is taken again when it reappears.
  struct Setting {
    double identity, sampling;
  };
  for (const auto [identity, sampling] : {Setting{0, 0}, Setting{0.9, 0}, Setting{0, 100}}) {
    SCOPED_TRACE("identity " + std::to_string(identity) + ", identity_sampling " + std::to_string(sampling));
    json params = {{"region", {38, 48, 24, 24}}, {"size", "region"},     {"motion", "constant_velocity"},
                   {"occlusion", 0.5},           {"identity", identity}, {"identity_sampling", sampling}};
    NodeHarness h = tracker(params);
    std::vector<double> xs;
    for (int i = 0; i < 12; ++i) {
      const IdentityScene s = identity_scene(i);
      h.push("image", s.prob);
      h.push("frame", s.frame);
      ASSERT_TRUE(h.step()) << h.error();
      xs.push_back(blobs_of(h).empty() ? -1 : blobs_of(h)[0].centroid[0]);
    }
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(xs[i], IdentityScene::kA - 0.5, 1) << "frame " << i;
    if (identity == 0 && sampling == 0) {
      EXPECT_GT(xs[5], IdentityScene::kB - 4) << "slid onto B";
      EXPECT_GT(xs[11], IdentityScene::kB - 6) << "and kept B";
    } else {
      for (int i = 5; i <= 7; ++i) EXPECT_EQ(xs[i], -1) << "B refused, coasting; frame " << i;
      for (int i = 8; i < 12; ++i) EXPECT_NEAR(xs[i], IdentityScene::kA, 4) << "A again; frame " << i;
      EXPECT_TRUE(h.all_events().empty()) << "three misses are no loss";
    }
  }
  EXPECT_THROW(tracker({{"region", {38, 48, 24, 24}}, {"identity", 0.9}}), std::exception);  // needs size region
  EXPECT_THROW(tracker({{"region", {38, 48, 24, 24}}, {"identity_sampling", 100}}), std::exception);
  NodeHarness no_frame = tracker({{"region", {38, 48, 24, 24}}, {"size", "region"}, {"identity", 0.9}});
  no_frame.push("image", identity_scene(0).prob);
  EXPECT_FALSE(no_frame.step());  // the identity test needs the colour frame
}

}  // namespace
}  // namespace fovea::testing

namespace fovea::testing {
namespace {

// n pixels, each one of `colours` (BGR, each in its own r–g–I bin) with equal probability.
cv::Mat draw_pixels(const std::vector<cv::Vec3b>& colours, int n, cv::RNG& rng) {
  cv::Mat m(1, n, CV_8UC3);
  for (int i = 0; i < n; ++i) m.at<cv::Vec3b>(0, i) = colours[rng.uniform(0, static_cast<int>(colours.size()))];
  return m;
}

TEST(AppearanceIdentity, SamplingYardstickIsTheExpectedDissimilarityOfTwoSamples) {
  // The sampling yardstick's premise: two samples of n and m independent pixels from one
  // distribution over B bins have E[1 − BC] ≈ (B − 1)/8 · (1/n + 1/m). Measured over 300 pairs
  // (fixed seed): the mean is within 10 % of that, and at sampling = 1 about as many pairs pass
  // as fail (the threshold is the mean of a skewed, χ²-like spread: somewhat more pass).
  const std::vector<cv::Vec3b> colours = {{200, 30, 30},   {30, 200, 30}, {30, 30, 200},
                                          {100, 100, 100}, {20, 20, 20},  {30, 200, 200}};
  constexpr int kPairs = 300, kN = 400, kM = 600;
  cv::RNG rng(5);
  double sum = 0;
  int passed = 0;
  for (int i = 0; i < kPairs; ++i) {
    ops::AppearanceIdentity id;
    id.configure(0, 1);
    const cv::Mat reference = draw_pixels(colours, kM, rng), sample = draw_pixels(colours, kN, rng);
    id.learn(id.measure(reference, {0, 0, kM, 1}), true);
    const ops::AppearanceIdentity::Candidate c = id.measure(sample, {0, 0, kN, 1});
    ASSERT_EQ(c.pixels, kN);
    sum += 1 - c.similarity;
    passed += id.passes(c);
  }
  const double expected = (static_cast<double>(colours.size()) - 1) / 8.0 * (1.0 / kN + 1.0 / kM);
  EXPECT_NEAR(sum / kPairs, expected, 0.1 * expected);
  EXPECT_GT(passed, kPairs * 0.45);
  EXPECT_LT(passed, kPairs * 0.75);
}

}  // namespace
}  // namespace fovea::testing
