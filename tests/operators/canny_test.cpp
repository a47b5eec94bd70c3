// edge.canny: edges of known shapes, grey and BGR input alike, the region of interest, errors.

#include <opencv2/imgproc.hpp>

#include "operator_test_support.hpp"
#include "operators/edge/canny.hpp"

namespace fovea::testing {
namespace {

// A 120x80 grey frame with two bright rectangles: (10, 10, 30, 40) and (70, 20, 30, 30).
cv::Mat two_rectangles() {
  cv::Mat m(80, 120, CV_8UC1, cv::Scalar(20));
  m(cv::Rect(10, 10, 30, 40)) = 220;
  m(cv::Rect(70, 20, 30, 30)) = 200;
  return m;
}

cv::Mat run_canny(json params, const cv::Mat& image, const Blobs* roi = nullptr) {
  NodeHarness h(builtin_registry(), "edge.canny", std::move(params));
  h.push("image", image.clone());
  if (roi) h.push("roi", *roi);
  EXPECT_TRUE(h.step()) << h.error();
  const cv::Mat* out = h.out<cv::Mat>("edges");
  EXPECT_NE(out, nullptr);
  return out ? out->clone() : cv::Mat();
}

Blob blob_at(int x, int y, int w, int h) {
  Blob b;
  b.bbox = {x, y, w, h};
  return b;
}

TEST(EdgeCanny, MatchesOpenCvOnTheWholeFrame) {
  const cv::Mat grey = two_rectangles();
  const cv::Mat edges = run_canny(json::object(), grey);
  cv::Mat expected;
  cv::Canny(grey, expected, 50, 150, 3, false);
  ASSERT_EQ(edges.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(edges, expected, cv::NORM_INF), 0);
  // The outline of both rectangles, nothing inside them.
  EXPECT_GE(cv::countNonZero(edges), (2 * (30 + 40) - 4) + (2 * (30 + 30) - 4));  // both perimeters
  EXPECT_EQ(cv::countNonZero(edges(cv::Rect(15, 15, 20, 30))), 0);
}

TEST(EdgeCanny, BgrFrameGivesTheEdgesOfItsGreyImage) {
  const cv::Mat grey = two_rectangles();
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  EXPECT_EQ(cv::norm(run_canny(json::object(), bgr), run_canny(json::object(), grey), cv::NORM_INF), 0);
}

TEST(EdgeCanny, L2NormAndApertureAreParameters) {
  const cv::Mat grey = two_rectangles();
  cv::Mat expected;
  cv::Canny(grey, expected, 100, 300, 5, true);
  const cv::Mat edges = run_canny({{"low", 100}, {"high", 300}, {"aperture", 5}, {"l2", true}}, grey);
  EXPECT_EQ(cv::norm(edges, expected, cv::NORM_INF), 0);
  // Thresholds are magnitudes in both norms (OpenCV squares them for l2): steps of 180 and 200
  // grey levels give 3x3 Sobel magnitudes of 4·180 on a side up to √2·4·200 ≈ 1131 at a corner,
  // so a high of 300 finds edges and a high of 1200 none.
  EXPECT_GT(cv::countNonZero(run_canny({{"low", 100}, {"high", 300}, {"l2", true}}, grey)), 0);
  EXPECT_EQ(cv::countNonZero(run_canny({{"low", 1200}, {"high", 1200}, {"l2", true}}, grey)), 0);
}

TEST(EdgeCanny, RoiLimitsEdgesToTheGrownFirstBlob) {
  const cv::Mat grey = two_rectangles();
  const Blobs roi{blob_at(12, 12, 26, 36), blob_at(70, 20, 30, 30)};  // only the first counts
  const cv::Mat edges = run_canny({{"margin", 4}}, grey, &roi);
  const cv::Rect region(8, 8, 34, 44);
  const cv::Mat full = run_canny(json::object(), grey);
  EXPECT_EQ(cv::countNonZero(edges(region)), cv::countNonZero(full(region)));
  EXPECT_EQ(cv::countNonZero(edges), cv::countNonZero(edges(region)));  // nothing outside
  EXPECT_EQ(cv::countNonZero(edges(cv::Rect(60, 0, 60, 80))), 0);      // the second rectangle
  EXPECT_EQ(cv::norm(edges(region), full(region), cv::NORM_INF), 0);
}

TEST(EdgeCanny, EmptyRoiAndRoiOutsideTheFrame) {
  const cv::Mat grey = two_rectangles();
  const Blobs none;
  EXPECT_EQ(cv::countNonZero(run_canny(json::object(), grey, &none)), cv::countNonZero(run_canny(json::object(), grey)));
  const Blobs outside{blob_at(500, 500, 10, 10)};
  EXPECT_EQ(cv::countNonZero(run_canny(json::object(), grey, &outside)), 0);
  EXPECT_EQ(ops::canny_region(&outside, 0, grey.size()).area(), 0);
}

TEST(EdgeCanny, BadInputAndParametersAreErrors) {
  EXPECT_ANY_THROW(NodeHarness(builtin_registry(), "edge.canny", {{"low", 200}, {"high", 100}}));
  EXPECT_ANY_THROW(NodeHarness(builtin_registry(), "edge.canny", {{"aperture", 4}}));
  NodeHarness h(builtin_registry(), "edge.canny");
  h.push("image", cv::Mat(10, 10, CV_32FC1, cv::Scalar(0)));
  EXPECT_FALSE(h.step());
  EXPECT_NE(h.error().find("mono8 or BGR8"), std::string::npos) << h.error();
}

}  // namespace
}  // namespace fovea::testing
