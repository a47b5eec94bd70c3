// color.convert: gray, HSV and NCC chromaticity of known colours; input checks; live target change.

#include <opencv2/imgproc.hpp>

#include "operator_test_support.hpp"

namespace fovea::testing {
namespace {

// A 2x2 BGR8 frame: one pure red, one (B, G, R) = (10, 20, 70), one black, one white pixel.
cv::Mat swatches() {
  cv::Mat m(2, 2, CV_8UC3);
  m.at<cv::Vec3b>(0, 0) = {0, 0, 255};
  m.at<cv::Vec3b>(0, 1) = {10, 20, 70};
  m.at<cv::Vec3b>(1, 0) = {0, 0, 0};
  m.at<cv::Vec3b>(1, 1) = {255, 255, 255};
  return m;
}

cv::Mat convert(NodeHarness& h, const cv::Mat& in) {
  h.push("image", in);
  EXPECT_TRUE(h.step()) << h.error();
  const cv::Mat* out = h.out<cv::Mat>("image");
  return out ? *out : cv::Mat();
}

NodeHarness converter(const std::string& to) {
  return NodeHarness(builtin_registry(), "color.convert", {{"to", to}});
}

TEST(ColorConvert, DefaultIsGrayWithOpenCVWeights) {
  NodeHarness h(builtin_registry(), "color.convert");
  const cv::Mat out = convert(h, swatches());
  ASSERT_EQ(out.type(), CV_8UC1);
  EXPECT_EQ(out.at<uchar>(0, 0), 76);  // 0.299 * 255
  EXPECT_EQ(out.at<uchar>(1, 0), 0);
  EXPECT_EQ(out.at<uchar>(1, 1), 255);
}

TEST(ColorConvert, GrayPassesMono8Through) {
  NodeHarness h = converter("gray");
  const cv::Mat mono(3, 3, CV_8UC1, cv::Scalar(42));
  const cv::Mat out = convert(h, mono);
  EXPECT_EQ(out.data, mono.data);  // no copy
}

TEST(ColorConvert, HsvUsesOpenCVEightBitRanges) {
  NodeHarness h = converter("hsv");
  const cv::Mat out = convert(h, swatches());
  ASSERT_EQ(out.type(), CV_8UC3);
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 255, 255));  // red: H 0, full S and V
  EXPECT_EQ(out.at<cv::Vec3b>(1, 1)[1], 0);                    // white: no saturation
}

TEST(ColorConvert, NccIsChromaticityRG) {
  NodeHarness h = converter("ncc");
  const cv::Mat out = convert(h, swatches());
  ASSERT_EQ(out.type(), CV_32FC2);
  EXPECT_FLOAT_EQ(out.at<cv::Vec2f>(0, 0)[0], 1.0f);
  EXPECT_FLOAT_EQ(out.at<cv::Vec2f>(0, 0)[1], 0.0f);
  EXPECT_NEAR(out.at<cv::Vec2f>(0, 1)[0], 0.7f, 1e-6);  // 70 / 100
  EXPECT_NEAR(out.at<cv::Vec2f>(0, 1)[1], 0.2f, 1e-6);  // 20 / 100
  EXPECT_EQ(out.at<cv::Vec2f>(1, 0), cv::Vec2f(0, 0));  // black: 0, not NaN
  EXPECT_NEAR(out.at<cv::Vec2f>(1, 1)[0], 1.0f / 3, 1e-6);
}

TEST(ColorConvert, NccIgnoresIntensity) {
  NodeHarness h = converter("ncc");
  cv::Mat dark(1, 1, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::Mat bright(1, 1, CV_8UC3, cv::Scalar(40, 80, 120));
  const cv::Vec2f a = convert(h, dark).at<cv::Vec2f>(0, 0);
  const cv::Vec2f b = convert(h, bright).at<cv::Vec2f>(0, 0);
  EXPECT_NEAR(a[0], b[0], 1e-6);
  EXPECT_NEAR(a[1], b[1], 1e-6);
}

TEST(ColorConvert, RejectsFramesThatAreNotBGR8) {
  NodeHarness h = converter("hsv");
  h.push("image", cv::Mat(2, 2, CV_8UC1, cv::Scalar(1)));
  EXPECT_FALSE(h.step());
  EXPECT_NE(h.error().find("expects a BGR8 image"), std::string::npos) << h.error();
  h.push("image", cv::Mat(2, 2, CV_32FC3, cv::Scalar::all(1)));
  EXPECT_FALSE(h.step());
  EXPECT_EQ(convert(h, swatches()).type(), CV_8UC3);  // the next good frame converts
}

TEST(ColorConvert, TargetChangesLive) {
  NodeHarness h = converter("gray");
  EXPECT_TRUE(h.spec().param("to")->dynamic);
  EXPECT_EQ(convert(h, swatches()).type(), CV_8UC1);
  h.set_param("to", "ncc");
  EXPECT_EQ(convert(h, swatches()).type(), CV_32FC2);
  EXPECT_THROW(h.set_param("to", "lab"), std::invalid_argument);
}

TEST(ColorConvert, EmptyWaveOutputsNothing) {
  NodeHarness h = converter("gray");
  ASSERT_TRUE(h.step());
  EXPECT_FALSE(h.output("image"));
}

}  // namespace
}  // namespace fovea::testing
