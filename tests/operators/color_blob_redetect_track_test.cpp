// track.color_blob after person.lost: a re-detection needs the mass of a detection
// (redetect_mass), and with redetect_near it is looked for where the track was lost first.

#include "color_blob_test_support.hpp"

namespace fovea::testing {
namespace {

NodeHarness tracker(json params) { return NodeHarness(builtin_registry(), "track.color_blob", std::move(params)); }

TEST(ColorBlobTracker, RedetectMassRefusesAWeakRegionAfterTheLoss) {
  // The target stands at x 40 and vanishes for seven frames (lost after the sixth); meanwhile a
  // weak region of its colour (20 × 20 px of value 40: 0.15 of the target's mass) lies at x 150.
  // Without redetect_mass the lost tracker takes it at once; with 0.5 it waits for the target,
  // which comes back at x 100, and reports person.found there.
  for (const double redetect : {0.0, 0.5}) {
    NodeHarness h =
        tracker({{"region", {28, 48, 24, 24}}, {"size", "region"}, {"occlusion", 0.5}, {"redetect_mass", redetect}});
    for (int i = 0; i < 3; ++i) step_prob(h, probability({40, 60}, false));
    cv::Mat weak(120, 200, CV_8UC1, cv::Scalar(0));
    weak(cv::Rect(140, 50, 20, 20)) = 40;
    std::vector<double> xs;
    for (int i = 0; i < 7; ++i) xs.push_back(step_prob(h, weak).x);
    cv::Mat back = probability({100, 60}, false);
    weak(cv::Rect(140, 50, 20, 20)).copyTo(back(cv::Rect(140, 50, 20, 20)));
    xs.push_back(step_prob(h, back).x);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(xs[i], -1) << "redetect " << redetect << ", frame " << i;  // occluded
    if (redetect == 0) {
      EXPECT_NEAR(xs[6], 149.5, 1) << "the weak region, taken on the first search after the loss";
    } else {
      EXPECT_EQ(xs[6], -1) << "too weak to be the person";
      EXPECT_NEAR(xs[7], 99.5, 1) << "the target again";
      EXPECT_EQ(count_events(h.all_events(), "person.found"), 1);
    }
  }
}

TEST(ColorBlobTracker, RedetectNearSearchesWhereTheTrackWasLostFirst) {
  // The target walks right at 4 px a frame (x 40, 44, 48) and is hidden for six frames (lost on
  // the sixth; predicted then at x 71.5). A larger region of its colour (the distractor, x 150–195)
  // is in the frame from then on. Without redetect_near the lost tracker takes the distractor at
  // once. With it the whole image is not searched for six more frames (lost_frames + 1), and the
  // target reappearing beside the prediction (x 70) is taken although the distractor is larger;
  // with no target the distractor is taken on the seventh frame after the loss.
  const cv::Mat empty(120, 200, CV_8UC1, cv::Scalar(0));
  cv::Mat distractor_only = empty.clone();
  distractor_only(cv::Rect(150, 10, 45, 100)) = 200;
  cv::Mat both = probability({70, 60}, true);
  for (const int setting : {0, 1, 2}) {  // off / on, target back / on, no target
    SCOPED_TRACE("setting " + std::to_string(setting));
    NodeHarness h = tracker({{"region", {28, 48, 24, 24}},
                             {"size", "region"},
                             {"motion", "constant_velocity"},
                             {"occlusion", 0.5},
                             {"redetect_mass", 0.5},
                             {"redetect_near", setting > 0}});
    for (const int x : {40, 44, 48}) EXPECT_NEAR(step_prob(h, probability({x, 60}, false)).x, x - 0.5, 0.5);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(step_prob(h, empty).x, -1);
    EXPECT_EQ(count_events(h.all_events(), "person.lost"), 1);
    if (setting == 0) {
      EXPECT_GT(step_prob(h, both).x, 150) << "the largest region, taken at once";
    } else if (setting == 1) {
      EXPECT_EQ(step_prob(h, distractor_only).x, -1) << "only where the track was lost";
      EXPECT_NEAR(step_prob(h, both).x, 69.5, 1) << "the target, beside the prediction";
      EXPECT_EQ(count_events(h.all_events(), "person.found"), 1);
    } else {
      for (int i = 0; i < 6; ++i) EXPECT_EQ(step_prob(h, distractor_only).x, -1) << "frame " << i;
      EXPECT_GT(step_prob(h, distractor_only).x, 150) << "then the whole image";
    }
  }
}

}  // namespace
}  // namespace fovea::testing
