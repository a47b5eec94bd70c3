// track.foreground: the first frame is the background; a block that moves is foreground, the
// still background is not; the weight passes only inside the foreground; a person who stops
// fades into the background.

#include <opencv2/imgproc.hpp>

#include "operator_test_support.hpp"

namespace fovea::testing {
namespace {

cv::Mat scene(int block_x) {
  cv::Mat f(80, 120, CV_8UC3, cv::Scalar(120, 120, 120));
  cv::rectangle(f, cv::Rect(5, 5, 20, 20), cv::Scalar(200, 200, 200), cv::FILLED);  // still wall detail
  if (block_x >= 0) f(cv::Rect(block_x, 30, 16, 30)) = cv::Scalar(30, 30, 30);      // the person
  return f;
}

const cv::Mat& step(NodeHarness& h, const cv::Mat& frame, const std::string& port = "mask") {
  h.push("image", frame);
  EXPECT_TRUE(h.step()) << h.error();
  return *h.out<cv::Mat>(port);
}

TEST(Foreground, MovingBlockIsForegroundStillSceneIsNot) {
  NodeHarness h(builtin_registry(), "track.foreground", {{"dilate", 0}});
  EXPECT_EQ(cv::countNonZero(step(h, scene(-1))), 0);  // the first frame is the background
  const cv::Mat& m = step(h, scene(50));
  EXPECT_EQ(m.at<uchar>(45, 58), 255);  // the block
  EXPECT_EQ(m.at<uchar>(15, 15), 0);    // the wall detail stood still
  EXPECT_EQ(cv::countNonZero(m), 16 * 30);
}

TEST(Foreground, WeightPassesOnlyInsideTheForeground) {
  NodeHarness h(builtin_registry(), "track.foreground", {{"dilate", 0}});
  const cv::Mat weight(80, 120, CV_8UC1, cv::Scalar(90));
  h.push("weight", weight);
  step(h, scene(-1), "image");
  h.push("weight", weight);
  const cv::Mat& out = step(h, scene(50), "image");
  EXPECT_EQ(out.at<uchar>(45, 58), 90);
  EXPECT_EQ(out.at<uchar>(15, 15), 0);
  EXPECT_EQ(out.at<uchar>(70, 100), 0);
}

TEST(Foreground, APersonWhoStopsFadesIntoTheBackground) {
  NodeHarness h(builtin_registry(), "track.foreground", {{"dilate", 0}, {"alpha", 0.2}});
  step(h, scene(-1));
  int first = 0, last = 0;
  for (int i = 0; i < 60; ++i) {
    const int n = cv::countNonZero(step(h, scene(50)));
    if (i == 0) first = n;
    last = n;
  }
  EXPECT_EQ(first, 16 * 30);
  EXPECT_EQ(last, 0);
}

TEST(Foreground, RejectsAWeightOfAnotherSize) {
  NodeHarness h(builtin_registry(), "track.foreground");
  h.push("weight", cv::Mat(10, 10, CV_8UC1, cv::Scalar(1)));
  h.push("image", scene(-1));
  EXPECT_FALSE(h.step());
  EXPECT_NE(h.error().find("weight"), std::string::npos) << h.error();
}

}  // namespace
}  // namespace fovea::testing

namespace fovea::testing {
namespace {

Blobs box_at(int x, int y, int w, int h) {
  Blob b;
  b.bbox = {x, y, w, h};
  return {b};
}

TEST(Foreground, RoiLimitsTheWork) {
  NodeHarness h(builtin_registry(), "track.foreground", {{"dilate", 0}, {"roi_scale", 1}, {"roi_margin", 2}});
  step(h, scene(-1));
  h.push("roi", box_at(80, 30, 20, 30));  // the window 78..101: the block at 50 is outside
  EXPECT_EQ(cv::countNonZero(step(h, scene(50))), 0);
  h.push("roi", box_at(50, 30, 16, 30));
  EXPECT_EQ(cv::countNonZero(step(h, scene(50))), 16 * 30);  // the background was not learnt there
}

TEST(Foreground, StartupRegionIsForegroundUntilThePersonLeavesIt) {
  // The person stands at x 50 in the first frame; the background behind it is unknown.
  NodeHarness h(builtin_registry(), "track.foreground", {{"dilate", 0}, {"region", {50, 30, 16, 30}}});
  EXPECT_EQ(cv::countNonZero(step(h, scene(50))), 16 * 30);  // no difference, yet foreground
  h.push("roi", box_at(54, 30, 16, 30));                     // moved 4 px: x 50..53 are left behind, seen now
  const cv::Mat m = step(h, scene(54)).clone();
  EXPECT_EQ(m.at<uchar>(45, 51), 0);
  EXPECT_EQ(m.at<uchar>(45, 60), 255);  // still under the person: unknown
  EXPECT_EQ(m.at<uchar>(45, 68), 255);  // the person's new pixels differ from the background
  h.push("roi", box_at(90, 30, 16, 30));
  const cv::Mat later = step(h, scene(90)).clone();
  EXPECT_EQ(cv::countNonZero(later(cv::Rect(50, 30, 16, 30))), 0);  // the place is background now
  EXPECT_EQ(later.at<uchar>(45, 95), 255);
}

}  // namespace
}  // namespace fovea::testing
