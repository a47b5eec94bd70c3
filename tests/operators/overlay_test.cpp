// draw.overlay: a BGR8 copy, masks tinted where they are set, blob boxes and crosses, labels, text.

#include <opencv2/core.hpp>

#include "operator_test_support.hpp"

namespace fovea::testing {
namespace {

const cv::Vec3b kGray(100, 100, 100);

cv::Mat gray_frame() { return cv::Mat(60, 80, CV_8UC3, cv::Scalar::all(100)); }

Blob green_blob() {
  Blob b;
  b.bbox = {20, 30, 30, 20};
  b.centroid = {35.2, 39.8};
  b.size = 400;
  b.color = "green";
  return b;
}

NodeHarness overlay(json params = json::object()) {
  return NodeHarness(builtin_registry(), "draw.overlay", std::move(params));
}

// Pixels of the BGR8 frames `a` and `b` that differ, inside `roi`.
int changed(const cv::Mat& a, const cv::Mat& b, cv::Rect roi) {
  int n = 0;
  for (int y = roi.y; y < roi.y + roi.height; ++y)
    for (int x = roi.x; x < roi.x + roi.width; ++x) n += a.at<cv::Vec3b>(y, x) != b.at<cv::Vec3b>(y, x) ? 1 : 0;
  return n;
}

TEST(Overlay, WithoutDrawingGivesACopyOfTheFrame) {
  NodeHarness h = overlay();
  const cv::Mat frame = gray_frame();
  h.push("image", frame);
  ASSERT_TRUE(h.step()) << h.error();
  const cv::Mat& out = *h.out<cv::Mat>("image");
  EXPECT_EQ(out.type(), CV_8UC3);
  EXPECT_NE(out.data, frame.data);  // a copy: the input packet stays untouched
  EXPECT_EQ(cv::norm(out, frame, cv::NORM_INF), 0);
}

TEST(Overlay, Mono8FrameIsDrawnOnInColour) {
  NodeHarness h = overlay();
  h.push("image", cv::Mat(10, 10, CV_8UC1, cv::Scalar(50)));
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_EQ(h.out<cv::Mat>("image")->type(), CV_8UC3);
  EXPECT_EQ(h.out<cv::Mat>("image")->at<cv::Vec3b>(5, 5), cv::Vec3b(50, 50, 50));
}

TEST(Overlay, TintsMaskedPixelsInTheMaskColour) {
  NodeHarness h = overlay({{"alpha", 0.5}});
  cv::Mat red(60, 80, CV_8UC1, cv::Scalar(0));
  red(cv::Rect(10, 10, 20, 20)) = 255;
  cv::Mat other(60, 80, CV_8UC1, cv::Scalar(0));
  other(cv::Rect(50, 40, 10, 10)) = 255;
  h.push("image", gray_frame());
  h.push("masks", Masks{{"red", red}, {"thing", other}});
  ASSERT_TRUE(h.step()) << h.error();
  const cv::Mat& out = *h.out<cv::Mat>("image");
  const cv::Vec3b tinted = out.at<cv::Vec3b>(15, 15);
  EXPECT_EQ(tinted[0], 50);
  EXPECT_EQ(tinted[1], 50);
  EXPECT_NEAR(tinted[2], 178, 1);  // (100 + 255) / 2
  EXPECT_EQ(out.at<cv::Vec3b>(5, 5), kGray);
  EXPECT_NE(out.at<cv::Vec3b>(45, 55), kGray);  // a name without a colour gets one from the palette
  EXPECT_EQ(changed(out, gray_frame(), {0, 0, 80, 60}), 20 * 20 + 10 * 10);  // only the masked pixels
}

TEST(Overlay, ZeroAlphaLeavesMasksInvisible) {
  NodeHarness h = overlay({{"alpha", 0.0}});
  h.push("image", gray_frame());
  h.push("masks", Masks{{"red", cv::Mat(60, 80, CV_8UC1, cv::Scalar(255))}});
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_EQ(cv::norm(*h.out<cv::Mat>("image"), gray_frame(), cv::NORM_INF), 0);
}

TEST(Overlay, DrawsBlobBoxesAndCentroidsInTheBlobColour) {
  NodeHarness h = overlay({{"label", false}, {"thickness", 1}});
  h.push("image", gray_frame());
  h.push("blobs", Blobs{green_blob()});
  ASSERT_TRUE(h.step()) << h.error();
  const cv::Mat& out = *h.out<cv::Mat>("image");
  const cv::Vec3b green(0, 255, 0);
  EXPECT_EQ(out.at<cv::Vec3b>(30, 25), green);  // top edge of the box (row, column)
  EXPECT_EQ(out.at<cv::Vec3b>(40, 20), green);  // left edge
  EXPECT_EQ(out.at<cv::Vec3b>(49, 49), green);  // bottom-right corner
  EXPECT_EQ(out.at<cv::Vec3b>(40, 35), green);  // centroid cross
  EXPECT_EQ(out.at<cv::Vec3b>(35, 25), kGray);  // inside the box, off the cross
  EXPECT_EQ(changed(out, gray_frame(), {0, 0, 80, 29}), 0);  // nothing above the box without a label
  EXPECT_EQ(changed(out, gray_frame(), {51, 0, 29, 60}), 0);  // nothing right of it
}

TEST(Overlay, LabelsBlobsWithTheirColourName) {
  NodeHarness labelled = overlay();
  labelled.push("image", gray_frame());
  labelled.push("blobs", Blobs{green_blob()});
  ASSERT_TRUE(labelled.step()) << labelled.error();
  EXPECT_GT(changed(*labelled.out<cv::Mat>("image"), gray_frame(), {20, 15, 40, 14}), 0);
}

TEST(Overlay, WritesTextAtTheTopLeft) {
  NodeHarness h = overlay();
  h.push("image", gray_frame());
  h.push("text", Text{"seq 12\nred: 3"});
  ASSERT_TRUE(h.step()) << h.error();
  const cv::Mat& out = *h.out<cv::Mat>("image");
  EXPECT_GT(changed(out, gray_frame(), {0, 0, 80, 20}), 0);   // first line
  EXPECT_GT(changed(out, gray_frame(), {0, 20, 80, 16}), 0);  // second line
  EXPECT_EQ(changed(out, gray_frame(), {0, 40, 80, 20}), 0);
}

TEST(Overlay, SameInputGivesTheSamePixels) {
  cv::Mat first;
  for (int run = 0; run < 2; ++run) {
    NodeHarness h = overlay();
    h.push("image", gray_frame());
    h.push("blobs", Blobs{green_blob()});
    h.push("text", Text{"x"});
    ASSERT_TRUE(h.step()) << h.error();
    if (run == 0) first = h.out<cv::Mat>("image")->clone();
    else EXPECT_EQ(cv::norm(*h.out<cv::Mat>("image"), first, cv::NORM_INF), 0);
  }
}

TEST(Overlay, MaskOfAnotherSizeOrAFloatFrameFailsTheWave) {
  NodeHarness h = overlay();
  h.push("image", gray_frame());
  h.push("masks", Masks{{"red", cv::Mat(10, 10, CV_8UC1, cv::Scalar(255))}});
  EXPECT_FALSE(h.step());
  EXPECT_NE(h.error().find("'red'"), std::string::npos) << h.error();
  h.push("image", cv::Mat(10, 10, CV_32FC1));
  EXPECT_FALSE(h.step());
  EXPECT_NE(h.error().find("BGR8 or mono8"), std::string::npos) << h.error();
}

}  // namespace
}  // namespace fovea::testing
