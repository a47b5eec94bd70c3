#pragma once
// Probability images and a step helper shared by the track.color_blob tests.

#include "person_test_support.hpp"

namespace fovea::testing {

// A probability image: the target (24 × 24 px at 128, its 16 × 16 core at 255) and, if asked, the
// distractor, a larger region of 200 (x 150–195).
inline cv::Mat probability(cv::Point target, bool distractor) {
  cv::Mat p(120, 200, CV_8UC1, cv::Scalar(0));
  p(cv::Rect(target.x - 12, target.y - 12, 24, 24)) = 128;
  p(cv::Rect(target.x - 8, target.y - 8, 16, 16)) = 255;
  if (distractor) p(cv::Rect(150, 10, 45, 100)) = 200;
  return p;
}

// Steps once with a probability image; the person's centroid, or (-1, -1) without one.
inline cv::Point2d step_prob(NodeHarness& h, const cv::Mat& p) {
  h.push("image", p);
  EXPECT_TRUE(h.step()) << h.error();
  const Blobs* out = h.out<Blobs>("blobs");
  EXPECT_NE(out, nullptr);
  const Blobs b = out ? *out : Blobs{};
  return b.empty() ? cv::Point2d(-1, -1) : cv::Point2d(b[0].centroid[0], b[0].centroid[1]);
}

}  // namespace fovea::testing
