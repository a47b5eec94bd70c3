// color.backproject: the probability image of a shirt's histogram, exact bin values on the model's
// own pixels, the threshold, dark pixels, and a model of the wrong type.

#include <opencv2/imgproc.hpp>

#include "person_test_support.hpp"

namespace fovea::testing {
namespace {

const cv::Rect kShirt(50, 20, 40, 60);

// A frame with a red-over-blue shirt, and the histogram model of that shirt.
struct Scene {
  cv::Mat frame, model;
};
Scene shirt_scene(int bins = 32) {
  Scene s{background(), {}};
  paint_shirt(s.frame, kShirt, cv::Scalar(40, 50, 190), cv::Scalar(180, 70, 40));
  NodeHarness h(builtin_registry(), "color.histogram_model", {{"region", rect_json(kShirt)}, {"bins", bins}});
  h.push("image", s.frame);
  EXPECT_TRUE(h.step()) << h.error();
  s.model = *h.out<cv::Mat>("model");
  return s;
}

cv::Mat backproject(const Scene& s, json params = json::object()) {
  NodeHarness h(builtin_registry(), "color.backproject", std::move(params));
  h.push("image", s.frame);
  h.push("model", s.model);
  EXPECT_TRUE(h.step()) << h.error();
  const cv::Mat* out = h.out<cv::Mat>("image");
  return out ? *out : cv::Mat();
}

TEST(Backproject, ShirtBrightBackgroundRemoved) {
  const Scene s = shirt_scene();
  const cv::Mat p = backproject(s);
  ASSERT_EQ(p.type(), CV_8UC1);
  ASSERT_EQ(p.size(), s.frame.size());
  // The default threshold (20/255 of the peak) drops only the shirt's rarest noise colours.
  EXPECT_GT(cv::countNonZero(p(kShirt)), 0.9 * kShirt.area());
  EXPECT_GT(cv::mean(p(kShirt))[0], 60);
  EXPECT_EQ(cv::countNonZero(p) - cv::countNonZero(p(kShirt)), 0);
}

TEST(Backproject, EachPixelGetsItsBinsValue) {
  const Scene s = shirt_scene(16);
  const cv::Mat p = backproject(s, {{"threshold", 0}});
  for (int y = kShirt.y; y < kShirt.br().y; y += 7)
    for (int x = kShirt.x; x < kShirt.br().x; x += 5) {
      const cv::Vec3b c = s.frame.at<cv::Vec3b>(y, x);
      const double sum = c[0] + c[1] + c[2];
      const int r = static_cast<int>(c[2] / sum * 16), g = static_cast<int>(c[1] / sum * 16);
      EXPECT_EQ(p.at<uchar>(y, x), cv::saturate_cast<uchar>(s.model.at<float>(r, g) * 255)) << x << ", " << y;
    }
}

TEST(Backproject, ThresholdRemovesLowValues) {
  const Scene s = shirt_scene();
  const cv::Mat all = backproject(s, {{"threshold", 0}});
  const cv::Mat high = backproject(s, {{"threshold", 100}});
  double lowest_kept = 0;
  cv::minMaxLoc(high, &lowest_kept, nullptr, nullptr, nullptr, high > 0);
  EXPECT_GE(lowest_kept, 100);
  EXPECT_EQ(cv::countNonZero(high), cv::countNonZero(all >= 100));
  EXPECT_LT(cv::countNonZero(high), cv::countNonZero(all));
}

TEST(Backproject, DarkPixelsAndBadModels) {
  Scene s = shirt_scene();
  s.frame(cv::Rect(50, 20, 10, 10)) = cv::Scalar(2, 2, 3);  // near black: no chromaticity
  EXPECT_EQ(cv::countNonZero(backproject(s, {{"threshold", 0}})(cv::Rect(50, 20, 10, 10))), 0);
  NodeHarness h(builtin_registry(), "color.backproject");
  h.push("image", s.frame);
  h.push("model", cv::Mat(32, 32, CV_8UC1, cv::Scalar(1)));
  EXPECT_FALSE(h.step());
  EXPECT_NE(h.error().find("float32 r–g histogram"), std::string::npos) << h.error();
}

}  // namespace
}  // namespace fovea::testing

namespace fovea::testing {
namespace {

TEST(Backproject, RoiComputesOnlyAroundTheBlob) {
  const Scene s = shirt_scene();
  const cv::Mat all = backproject(s);
  NodeHarness h(builtin_registry(), "color.backproject", {{"roi_scale", 1}, {"roi_margin", 4}});
  Blob b;
  b.bbox = {50, 20, 20, 30};  // the shirt's upper left part; window 46..73 × 16..53
  h.push("roi", Blobs{b});
  h.push("image", s.frame);
  h.push("model", s.model);
  ASSERT_TRUE(h.step()) << h.error();
  const cv::Mat p = *h.out<cv::Mat>("image");
  ASSERT_EQ(p.size(), s.frame.size());
  const cv::Rect window(46, 16, 28, 38);
  EXPECT_EQ(cv::countNonZero(p != all), cv::countNonZero(all) - cv::countNonZero(all(window)));
  EXPECT_EQ(cv::countNonZero(p(window) != all(window)), 0);
}

}  // namespace
}  // namespace fovea::testing
