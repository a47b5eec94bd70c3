// track.person_mask: the dilated colour pixels of the blob's box, the head rectangle above it, the
// optional legs below it, every blob, the roi, and an empty mask without a blob.

#include <opencv2/imgproc.hpp>

#include "operator_test_support.hpp"
#include "operators/track/person_mask.hpp"

namespace fovea::testing {
namespace {

constexpr int kW = 160, kH = 120;

Blob blob_at(int x, int y, int w, int h) {
  Blob b;
  b.bbox = {x, y, w, h};
  b.color = "person";
  return b;
}

// The shirt: a 20 × 30 colour block at (60, 50), and a stray colour pixel outside its box.
cv::Mat support() {
  cv::Mat s(kH, kW, CV_8UC1, cv::Scalar(0));
  s(cv::Rect(60, 50, 20, 30)) = 200;
  s.at<uchar>(10, 10) = 255;
  return s;
}

struct Step {
  cv::Mat mask;
  Blobs roi;
};

Step run(NodeHarness& h, const Blobs& blobs, const cv::Mat& s) {
  h.push("blobs", blobs);
  h.push("support", s);
  EXPECT_TRUE(h.step()) << h.error();
  Step r;
  if (const auto* m = h.out<cv::Mat>("mask")) r.mask = *m;
  if (const auto* b = h.out<Blobs>("roi")) r.roi = *b;
  return r;
}

TEST(PersonMask, DilatedBlobPlusHeadRectangle) {
  NodeHarness h(builtin_registry(), "track.person_mask", {{"dilate", 4}, {"head_height", 0.5}, {"head_width", 0.5}});
  const Step s = run(h, {blob_at(60, 50, 20, 30)}, support());
  ASSERT_EQ(s.mask.size(), cv::Size(kW, kH));
  ASSERT_EQ(s.mask.type(), CV_8UC1);
  EXPECT_EQ(s.mask.at<uchar>(65, 70), 255);  // the shirt
  EXPECT_EQ(s.mask.at<uchar>(65, 83), 255);  // 4 px right of its edge (x = 79): inside the disk
  EXPECT_EQ(s.mask.at<uchar>(65, 85), 0);    // 6 px: outside
  EXPECT_EQ(s.mask.at<uchar>(10, 10), 0);    // colour outside the blob's box never counts
  // Head: 10 × 15 centred above the box, rows 35..49, columns 65..74.
  EXPECT_EQ(s.mask.at<uchar>(36, 65), 255);
  EXPECT_EQ(s.mask.at<uchar>(36, 74), 255);
  EXPECT_EQ(s.mask.at<uchar>(36, 63), 0);
  EXPECT_EQ(s.mask.at<uchar>(34, 70), 0);
  EXPECT_EQ(s.mask.at<uchar>(95, 70), 0);  // no legs by default
  ASSERT_EQ(s.roi.size(), 1u);
  EXPECT_EQ(s.roi[0].bbox, (std::array<int, 4>{56, 35, 28, 49}));  // the shirt ± 4, the head's top
}

TEST(PersonMask, LegsAndEveryBlob) {
  NodeHarness h(builtin_registry(), "track.person_mask", {{"dilate", 0}, {"head_height", 0}, {"legs_height", 1}});
  cv::Mat sup = support();
  sup(cv::Rect(120, 20, 10, 10)) = 90;
  const Step s = run(h, {blob_at(60, 50, 20, 30), blob_at(120, 20, 10, 10)}, sup);
  EXPECT_EQ(s.mask.at<uchar>(95, 70), 255);  // legs: the box's width, its height again below
  EXPECT_EQ(s.mask.at<uchar>(95, 59), 0);
  EXPECT_EQ(s.mask.at<uchar>(81, 70), 255);
  EXPECT_EQ(s.mask.at<uchar>(25, 125), 255);  // the second blob
  EXPECT_EQ(s.mask.at<uchar>(35, 125), 255);  // and its legs (rows 30..39)
  EXPECT_EQ(s.mask.at<uchar>(41, 125), 0);
  EXPECT_EQ(s.mask.at<uchar>(49, 70), 0);  // no head
  EXPECT_EQ(cv::countNonZero(s.mask), 20 * 30 * 2 + 10 * 10 * 2);
}

TEST(PersonMask, NoBlobNoMask) {
  NodeHarness h(builtin_registry(), "track.person_mask");
  const Step s = run(h, {}, support());
  ASSERT_EQ(s.mask.size(), cv::Size(kW, kH));
  EXPECT_EQ(cv::countNonZero(s.mask), 0);
  EXPECT_TRUE(s.roi.empty());
}

TEST(PersonMask, RejectsAColourSupportImage) {
  NodeHarness h(builtin_registry(), "track.person_mask");
  h.push("blobs", Blobs{blob_at(1, 1, 5, 5)});
  h.push("support", cv::Mat(kH, kW, CV_8UC3, cv::Scalar(0, 0, 0)));
  EXPECT_FALSE(h.step());
  EXPECT_NE(h.error().find("mono8"), std::string::npos) << h.error();
}

}  // namespace
}  // namespace fovea::testing

namespace fovea::testing {
namespace {

TEST(PersonMask, GateLimitsTheRectanglesAndLegsWidth) {
  NodeHarness h(builtin_registry(), "track.person_mask",
                {{"dilate", 0}, {"head_height", 0.5}, {"head_width", 0.5}, {"legs_height", 1}, {"legs_width", 2}});
  cv::Mat gate(kH, kW, CV_8UC1, cv::Scalar(0));
  gate(cv::Rect(0, 0, 70, kH)) = 255;  // only the left half of the person moves
  h.push("gate", gate);
  const Step s = run(h, {blob_at(60, 50, 20, 30)}, support());
  EXPECT_EQ(s.mask.at<uchar>(36, 66), 255);  // head, left of x = 70
  EXPECT_EQ(s.mask.at<uchar>(36, 72), 0);    // head, gated out
  EXPECT_EQ(s.mask.at<uchar>(65, 75), 255);  // the colour pixels are not gated
  EXPECT_EQ(s.mask.at<uchar>(95, 52), 255);  // legs: twice the width, x 50..89
  EXPECT_EQ(s.mask.at<uchar>(95, 49), 0);
  EXPECT_EQ(s.mask.at<uchar>(95, 75), 0);  // gated out
}

}  // namespace
}  // namespace fovea::testing
