// color.ncc_model: the model's rectangle against the region's statistics, the integer pixel test
// against a float reference, rebuilding from a region packet or the rebuild flag, the intensity
// band for dark clothes, and errors for bad regions.

#include <cmath>

#include "operators/color/person_models.hpp"
#include "person_test_support.hpp"

namespace fovea::testing {
namespace {

const cv::Rect kShirt(50, 20, 40, 60);
const cv::Scalar kBlue(180, 70, 40);  // BGR

NodeHarness ncc(json params) { return NodeHarness(builtin_registry(), "color.ncc_model", std::move(params)); }

cv::Mat shirt_frame() {
  cv::Mat f = background();
  paint_shirt(f, kShirt, kBlue);
  return f;
}

const cv::Mat& mask_of(NodeHarness& h) {
  const Masks* m = h.out<Masks>("masks");
  EXPECT_TRUE(m && m->size() == 1);
  static const cv::Mat none;
  return m && !m->empty() ? m->front().mask : none;
}

double fraction_set(const cv::Mat& mask, const cv::Rect& r) {
  return cv::countNonZero(mask(r)) / static_cast<double>(r.area());
}

TEST(NccModel, RectangleIsMeanPlusMinusKSigmaOfTheRegion) {
  const cv::Mat f = shirt_frame();
  const cv::Rect region(60, 30, 20, 30);
  NodeHarness h = ncc({{"region", rect_json(region)}});
  h.push("image", f);
  ASSERT_TRUE(h.step()) << h.error();
  // Reference statistics, computed with a division per pixel.
  double n = 0, sr = 0, sg = 0, qr = 0, qg = 0;
  for (int y = region.y; y < region.br().y; ++y)
    for (int x = region.x; x < region.br().x; ++x) {
      const cv::Vec3b p = f.at<cv::Vec3b>(y, x);
      const double s = p[0] + p[1] + p[2], r = p[2] / s, g = p[1] / s;
      sr += r, sg += g, qr += r * r, qg += g * g, ++n;
    }
  const double mr = sr / n, mg = sg / n, sdr = std::sqrt(qr / n - mr * mr), sdg = std::sqrt(qg / n - mg * mg);
  const JsonValue* model = h.out<JsonValue>("model");
  ASSERT_NE(model, nullptr);
  const json& m = model->value;
  EXPECT_EQ(m["kind"], "ncc");
  EXPECT_EQ(m["pixels"], 600);
  EXPECT_NEAR(m["mean"][0].get<double>(), mr, 1e-9);
  EXPECT_NEAR(m["sigma"][1].get<double>(), sdg, 1e-9);
  EXPECT_NEAR(m["r"][0].get<double>(), mr - sdr, 1.0 / 4096);
  EXPECT_NEAR(m["r"][1].get<double>(), mr + sdr, 1.0 / 4096);
  EXPECT_NEAR(m["g"][0].get<double>(), mg - sdg, 1.0 / 4096);
  EXPECT_NEAR(m["g"][1].get<double>(), mg + sdg, 1.0 / 4096);
  ASSERT_EQ(h.events().size(), 1u);
  EXPECT_EQ(h.events()[0].name, "model.built");

  // Next frame: the mask, but no new model.
  h.push("image", f);
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_EQ(h.out<JsonValue>("model"), nullptr);
  EXPECT_TRUE(h.events().empty());
  const cv::Mat& mask = mask_of(h);
  EXPECT_EQ(h.out<Masks>("masks")->front().name, "person");
  // k = 1 in two dimensions keeps about 0.68² of a Gaussian shirt, and nothing of the background.
  EXPECT_GT(fraction_set(mask, kShirt), 0.35);
  EXPECT_EQ(cv::countNonZero(mask) - cv::countNonZero(mask(kShirt)), 0);
}

TEST(NccModel, WiderKTakesInTheWholeShirt) {
  NodeHarness h = ncc({{"region", rect_json({60, 30, 20, 30})}, {"k", 3}});
  h.push("image", shirt_frame());
  ASSERT_TRUE(h.step()) << h.error();
  const cv::Mat& mask = mask_of(h);
  EXPECT_GT(fraction_set(mask, kShirt), 0.97);
  EXPECT_LT(cv::countNonZero(mask) - cv::countNonZero(mask(kShirt)), 10);
}

TEST(NccModel, IntegerTestEqualsTheDividedChromaticity) {
  cv::Mat f(64, 64, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(f, cv::RNG::UNIFORM, 0, 256);
  NodeHarness h = ncc({{"region", rect_json({0, 0, 64, 64})}, {"k", 0.5}, {"min_intensity", 0}});
  h.push("image", f);
  ASSERT_TRUE(h.step()) << h.error();
  const json& m = h.out<JsonValue>("model")->value;
  const double rl = m["r"][0], rh = m["r"][1], gl = m["g"][0], gh = m["g"][1];
  const cv::Mat& mask = mask_of(h);
  int inside = 0;
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) {
      const cv::Vec3b p = f.at<cv::Vec3b>(y, x);
      const double s = p[0] + p[1] + p[2];
      const bool in = s > 0 && p[2] / s >= rl && p[2] / s <= rh && p[1] / s >= gl && p[1] / s <= gh;
      inside += in;
      ASSERT_EQ(mask.at<uchar>(y, x) != 0, in) << "pixel " << x << ", " << y;
    }
  EXPECT_GT(inside, 100);  // the test compared something on both sides
  EXPECT_LT(inside, 64 * 64 - 100);
}

TEST(NccModel, ARegionPacketOrTheRebuildFlagBuildsANewModel) {
  cv::Mat f = shirt_frame();
  const cv::Rect red_shirt(110, 20, 30, 50);
  paint_shirt(f, red_shirt, cv::Scalar(40, 50, 190));
  NodeHarness h = ncc({{"region", rect_json({60, 30, 20, 30})}, {"k", 2.5}});
  h.push("image", f);
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_GT(fraction_set(mask_of(h), kShirt), 0.9);
  EXPECT_EQ(cv::countNonZero(mask_of(h)(red_shirt)), 0);

  h.push("region", JsonValue{{{"region", rect_json({115, 30, 20, 30})}}});
  h.push("image", f);
  ASSERT_TRUE(h.step()) << h.error();
  ASSERT_EQ(h.events().size(), 1u);
  EXPECT_EQ(h.events()[0].payload["region"], rect_json({115, 30, 20, 30}));
  EXPECT_GT(fraction_set(mask_of(h), red_shirt), 0.9);
  EXPECT_EQ(cv::countNonZero(mask_of(h)(kShirt)), 0);

  h.push("image", f);  // the same region packet (latest) does not rebuild again
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_TRUE(h.events().empty());

  h.set_param("rebuild", true);
  h.push("image", f);
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_EQ(h.events().size(), 1u);
  EXPECT_NE(h.out<JsonValue>("model"), nullptr);
}

TEST(NccModel, IntensityBandTellsADarkShirtFromAWhiteWall) {
  cv::Mat f = background();
  f(cv::Rect(0, 0, 40, 120)) = cv::Scalar(228, 230, 226);  // a white wall
  const cv::Rect dark(60, 20, 40, 60);
  paint_shirt(f, dark, cv::Scalar(28, 26, 25));
  const json region = rect_json({70, 30, 20, 30});
  NodeHarness plain = ncc({{"region", region}, {"k", 2}});
  NodeHarness band = ncc({{"region", region}, {"k", 2}, {"intensity", "model"}});
  for (NodeHarness* h : {&plain, &band}) {
    h->push("image", f);
    ASSERT_TRUE(h->step()) << h->error();
  }
  // Chromaticity alone: the grey background and the wall look like the black shirt (paper §4.1.1).
  EXPECT_GT(fraction_set(mask_of(plain), {0, 0, 40, 120}), 0.3);
  EXPECT_EQ(cv::countNonZero(mask_of(band)(cv::Rect(0, 0, 40, 120))), 0);
  EXPECT_GT(fraction_set(mask_of(band), dark), 0.5);
  const json& m = band.out<JsonValue>("model")->value;
  EXPECT_LT(m["intensity"][1].get<double>(), 60);
}

TEST(NccModel, BadRegionsAreReported) {
  EXPECT_THROW(ncc({{"region", {1, 2}}}), std::exception);
  NodeHarness h = ncc({{"region", rect_json({500, 500, 10, 10})}});
  h.push("image", shirt_frame());
  EXPECT_FALSE(h.step());
  EXPECT_NE(h.error().find("outside the 160x120 frame"), std::string::npos) << h.error();
  NodeHarness dark = ncc({{"region", rect_json({0, 0, 10, 10})}, {"min_intensity", 250}});
  dark.push("image", shirt_frame());
  EXPECT_FALSE(dark.step());
  EXPECT_NE(dark.error().find("min_intensity"), std::string::npos) << dark.error();
}

TEST(NccModel, DefaultRegionIsTheImageCentre) {
  cv::Mat f = background();
  paint_shirt(f, {50, 30, 60, 50}, kBlue);  // covers the middle quarter × third of 160x120
  NodeHarness h = ncc({{"k", 2.5}});
  h.push("image", f);
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_EQ(h.out<JsonValue>("model")->value["region"], rect_json({60, 40, 40, 40}));
  EXPECT_GT(fraction_set(mask_of(h), {50, 30, 60, 50}), 0.9);
}

// startup-person then follow-person: the first node waits `after` seconds, builds the model and
// stores it under a new person id; a second node (the follower's) starts with that model.
TEST(NccModel, StoresTheModelUnderAPersonIdAfterTheDelayAndAFollowerStartsWithIt) {
  ops::PersonModels::clear();
  const cv::Mat f = shirt_frame();
  NodeHarness startup = ncc({{"region", rect_json({60, 30, 20, 30})}, {"after", 1.0}, {"store", "new"}, {"k", 2}});
  for (double t : {10.0, 10.5}) {  // the node's first frame at 10 s: nothing before 11 s
    startup.clock().set(t);
    startup.push("image", f);
    ASSERT_TRUE(startup.step()) << startup.error();
    EXPECT_EQ(startup.out<JsonValue>("model"), nullptr) << t;
    EXPECT_EQ(startup.out<Masks>("masks"), nullptr) << t;
  }
  startup.clock().set(11.0);
  startup.push("image", f);
  ASSERT_TRUE(startup.step()) << startup.error();
  ASSERT_EQ(startup.events().size(), 1u);
  EXPECT_EQ(startup.events()[0].name, "model.built");
  EXPECT_EQ(startup.events()[0].payload["id"], "person-1");
  ASSERT_NE(startup.out<JsonValue>("model"), nullptr);
  EXPECT_EQ(startup.out<JsonValue>("model")->value["id"], "person-1");
  const cv::Mat built = mask_of(startup).clone();

  NodeHarness follower = ncc({{"person", "person-1"}, {"k", 2}});
  follower.push("image", f);
  ASSERT_TRUE(follower.step()) << follower.error();
  EXPECT_TRUE(follower.events().empty());  // no model of its own
  EXPECT_EQ(follower.out<JsonValue>("model"), nullptr);
  EXPECT_EQ(cv::countNonZero(mask_of(follower) != built), 0);
  EXPECT_GT(fraction_set(mask_of(follower), kShirt), 0.9);

  // A named id is kept under that name, and a second "new" one gets the next number.
  NodeHarness named = ncc({{"region", rect_json({60, 30, 20, 30})}, {"store", "anna"}});
  named.push("image", f);
  ASSERT_TRUE(named.step()) << named.error();
  EXPECT_EQ(named.events().at(0).payload["id"], "anna");
  EXPECT_TRUE(ops::PersonModels::get("anna").has_value());
  NodeHarness second = ncc({{"store", "new"}});
  second.push("image", f);
  ASSERT_TRUE(second.step()) << second.error();
  EXPECT_EQ(second.events().at(0).payload["id"], "person-2");
}

TEST(NccModel, AFollowerOfAPersonWithoutAModelIsAConfigurationError) {
  ops::PersonModels::clear();
  try {
    NodeHarness h = ncc({{"person", "person-9"}});
    FAIL() << "configured with a person nobody stored";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("person-9"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fovea::testing
