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
// The alternative yardstick (`sampling`, docs/person-following-eval.md, fifth round) needs no
// history, so the first frames of a track are judged like the later ones: if the candidate's n
// pixels and the reference's n_r were drawn independently from one distribution over B bins,
// 8 · (1 − BC) / (1/n + 1/n_r) would be approximately χ² with B − 1 degrees of freedom (the
// Hellinger distance's delta-method expansion), so E[1 − BC] = (B − 1)/8 · (1/n + 1/n_r). The pixels
// of a box are not independent (neighbours share a colour, the box shifts over the person), and
// the target's own 1 − BC is one to two orders of magnitude above that expectation; `sampling` is
// the multiple of it beyond which a candidate is someone else. Its scale still follows the box: a
// small box with many bins (PETS09-S2L1: n ≈ 480, B ≈ 17) varies more by chance than a large one
// with few (TUD-Campus: n ≈ 1900, B ≈ 5). n_r and B are the startup detection's (the reference's
// first sample); B counts at least two bins, so a one-colour reference still allows some change.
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
    int pixels = 0;  // pixels counted (R + G + B > 0)
  };

  // fraction: the ratio test (0 = off); sampling: the multiple of the sampling expectation
  // (0 = off). A candidate must pass every test that is on; both off: nothing is measured or learnt.
  void configure(double fraction, double sampling = 0);
  bool enabled() const { return fraction_ > 0 || sampling_ > 0; }

  Candidate measure(const cv::Mat& bgr, const cv::Rect& box) const;
  bool passes(const Candidate& c) const;
  // An accepted detection: the first one becomes the reference; later ones teach the reference
  // and the yardstick only when `clear` (the person unoccluded).
  void learn(const Candidate& c, bool clear);

 private:
  bool passes_ratio(const Candidate& c) const;
  bool passes_sampling(const Candidate& c) const;

  double fraction_ = 0, sampling_ = 0;
  cv::Mat reference_;
  int reference_pixels_ = 0, reference_bins_ = 0;  // of the startup sample
  std::optional<double> mean_;
};

// Σ √(a_i · b_i) of two histograms that each sum to 1.
double bhattacharyya_coefficient(const cv::Mat& a, const cv::Mat& b);

}  // namespace fovea::ops
