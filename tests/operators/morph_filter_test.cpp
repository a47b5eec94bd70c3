// morph.filter: pixel counts of known shapes after each operation, kernels, both ports.

#include <opencv2/imgproc.hpp>

#include "operator_test_support.hpp"

namespace fovea::testing {
namespace {

// A 30x30 mask with a 7x7 square at (5, 5) and a lone pixel at (25, 25).
cv::Mat square_and_speck() {
  cv::Mat m(30, 30, CV_8UC1, cv::Scalar(0));
  m(cv::Rect(5, 5, 7, 7)) = 255;
  m.at<uchar>(25, 25) = 255;
  return m;
}

cv::Mat single_pixel() {
  cv::Mat m(15, 15, CV_8UC1, cv::Scalar(0));
  m.at<uchar>(7, 7) = 255;
  return m;
}

NodeHarness filter(json params) { return NodeHarness(builtin_registry(), "morph.filter", std::move(params)); }

// Runs the filter on one mask and returns the number of set pixels.
int filtered_pixels(json params, const cv::Mat& mask) {
  NodeHarness h = filter(std::move(params));
  h.push("masks", Masks{{"red", mask}});
  EXPECT_TRUE(h.step()) << h.error();
  const Masks* out = h.out<Masks>("masks");
  EXPECT_NE(out, nullptr);
  return out ? cv::countNonZero(out->at(0).mask) : -1;
}

TEST(MorphFilter, ErodeDilateWithARectKernel) {
  const cv::Mat m = square_and_speck();
  EXPECT_EQ(filtered_pixels({{"op", "erode"}, {"shape", "rect"}}, m), 5 * 5);
  EXPECT_EQ(filtered_pixels({{"op", "dilate"}, {"shape", "rect"}}, m), 9 * 9 + 3 * 3);
  EXPECT_EQ(filtered_pixels({{"op", "dilate"}, {"shape", "rect"}, {"iterations", 2}}, m), 11 * 11 + 5 * 5);
  EXPECT_EQ(filtered_pixels({{"op", "erode"}, {"shape", "rect"}, {"size", 7}}, m), 1);
}

TEST(MorphFilter, OpenRemovesSpecksAndCloseFillsHoles) {
  EXPECT_EQ(filtered_pixels({{"shape", "rect"}}, square_and_speck()), 7 * 7);  // default op: open
  cv::Mat holed = square_and_speck();
  holed.at<uchar>(8, 8) = 0;
  EXPECT_EQ(filtered_pixels({{"op", "close"}, {"shape", "rect"}}, holed), 7 * 7 + 1);
}

TEST(MorphFilter, KernelShapes) {
  EXPECT_EQ(filtered_pixels({{"op", "dilate"}, {"shape", "rect"}, {"size", 5}}, single_pixel()), 25);
  EXPECT_EQ(filtered_pixels({{"op", "dilate"}, {"shape", "cross"}, {"size", 5}}, single_pixel()), 9);
  // OpenCV's 5x5 ellipse: the middle pixel of the top and bottom rows, the three rows between full.
  EXPECT_EQ(filtered_pixels({{"op", "dilate"}, {"shape", "ellipse"}, {"size", 5}}, single_pixel()), 1 + 15 + 1);
}

TEST(MorphFilter, BorderNeverErodes) {
  cv::Mat full(10, 10, CV_8UC1, cv::Scalar(255));
  EXPECT_EQ(filtered_pixels({{"op", "erode"}, {"size", 5}}, full), 100);
}

TEST(MorphFilter, KeepsMaskNamesAndOrder) {
  NodeHarness h = filter({{"op", "erode"}, {"shape", "rect"}});
  h.push("masks", Masks{{"red", square_and_speck()}, {"green", single_pixel()}, {"none", cv::Mat()}});
  ASSERT_TRUE(h.step()) << h.error();
  const Masks& out = *h.out<Masks>("masks");
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].name, "red");
  EXPECT_EQ(out[1].name, "green");
  EXPECT_EQ(out[2].name, "none");
  EXPECT_EQ(cv::countNonZero(out[1].mask), 0);
  EXPECT_TRUE(out[2].mask.empty());
  EXPECT_FALSE(h.output("image"));
}

TEST(MorphFilter, FiltersAnImageOnItsOwnPort) {
  NodeHarness h = filter({{"op", "dilate"}, {"shape", "rect"}});
  cv::Mat gray(9, 9, CV_8UC1, cv::Scalar(10));
  gray.at<uchar>(4, 4) = 200;
  h.push("image", gray);
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_FALSE(h.output("masks"));
  const cv::Mat& out = *h.out<cv::Mat>("image");
  EXPECT_EQ(cv::countNonZero(out == 200), 9);
  EXPECT_EQ(out.at<uchar>(0, 0), 10);
}

TEST(MorphFilter, OperationChangesLive) {
  NodeHarness h = filter({{"op", "erode"}, {"shape", "rect"}});
  EXPECT_TRUE(h.spec().param("op")->dynamic);
  h.set_param("op", "dilate");
  h.push("masks", Masks{{"red", single_pixel()}});
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_EQ(cv::countNonZero(h.out<Masks>("masks")->at(0).mask), 9);
}

TEST(MorphFilter, RejectsOutOfRangeParameters) {
  EXPECT_THROW(filter({{"size", 0}}), std::invalid_argument);
  EXPECT_THROW(filter({{"size", 100}}), std::invalid_argument);
  EXPECT_THROW(filter({{"iterations", 21}}), std::invalid_argument);
  EXPECT_THROW(filter({{"op", "tophat"}}), std::invalid_argument);
}

}  // namespace
}  // namespace fovea::testing
