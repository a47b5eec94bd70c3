#pragma once
// The appearance identity test of track.color_blob (beyond the paper): is the region the colour
// window settled on still the person it started on, or a second person of similar colour mass?
//
// The appearance of a box is its r–g–I histogram (kBins × kBins chromaticity bins, kIntensityBins
// intensity bins, every pixel with R + G + B > 0; rgi_bin_index), normalised to sum 1; two
// appearances are compared by their Bhattacharyya coefficient BC = Σ √(h_i · r_i) (1: the same
// distribution, 0: disjoint). The colour model of the probability image is discriminative and
// sees only the colours the person does not share with its surround; this test looks at every
// colour of the box, so a second person whose jacket lights the same model bins but whose
// trousers, hood or skin differ compares lower than the person itself does.
//
// Both the reference and the yardstick adapt, so that a person who turns or walks into other
// light keeps its identity, while a sudden change (a window jumping or sliding onto a neighbour
// within a few frames) is refused:
//   * the reference r is the first detection's histogram, then r ← (1 − a)·r + a·h per clear
//     detection only (a = kLearnRate, the rate of the colour tracker's mean mass; clear = the
//     caller's judgement, track.color_blob: probability mass at or above its running mean), so a
//     partial occluder or half a neighbour never enters it;
//   * the yardstick is the running mean μ (same rate) of the BC every accepted detection after
//     the first had against r, i.e. how similar the target itself has looked recently (learnt
//     from clear detections only, it was never learnt on real tracks, whose mass falls from the
//     startup frame on: docs/person-following-eval.md, fourth round);
//   * a candidate passes when BC ≥ fraction · μ (always while μ is unknown: the second frame).
// A fixed threshold against the startup appearance fails on real sequences (persons turn, the
// light changes along the path; docs/person-following-eval.md, third round).

#include <optional>

#include <opencv2/core.hpp>

namespace fovea::ops {

class AppearanceIdentity {
 public:
  static constexpr int kBins = 8, kIntensityBins = 3;
  static constexpr double kLearnRate = 0.1;

  // A box's appearance and its similarity to the reference (1 while there is none).
  struct Candidate {
    cv::Mat hist;  // CV_64F, 1 × kBins² · kIntensityBins, sums to 1 (all 0 for a black box)
    double similarity = 1;
  };

  // fraction 0 = off: every candidate passes and nothing is learnt.
  void configure(double fraction);
  bool enabled() const { return fraction_ > 0; }

  Candidate measure(const cv::Mat& bgr, const cv::Rect& box) const;
  bool passes(const Candidate& c) const;
  // An accepted detection: the first one becomes the reference; later ones teach the reference
  // and the yardstick only when `clear` (the person unoccluded).
  void learn(const Candidate& c, bool clear);

 private:
  double fraction_ = 0;
  cv::Mat reference_;
  std::optional<double> mean_;
};

// Σ √(a_i · b_i) of two histograms that each sum to 1.
double bhattacharyya_coefficient(const cv::Mat& a, const cv::Mat& b);

}  // namespace fovea::ops
