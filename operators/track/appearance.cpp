#include "operators/track/appearance.hpp"

#include <algorithm>
#include <cmath>

#include "operators/color/histogram_model.hpp"

namespace fovea::ops {

// The coefficient Σ√(a·b) itself: cv::compareHist's HISTCMP_BHATTACHARYYA takes only CV_32F
// histograms and returns the distance √(1 − Σ√(a·b)/√(Σa·Σb)), so these double histograms would be
// converted every frame and the coefficient recovered from the distance.
double bhattacharyya_coefficient(const cv::Mat& a, const cv::Mat& b) {
  CV_Assert(a.size() == b.size() && a.type() == CV_64FC1 && b.type() == CV_64FC1);
  double sum = 0;
  const double* pa = a.ptr<double>();
  const double* pb = b.ptr<double>();
  for (int i = 0; i < a.cols; ++i) sum += std::sqrt(pa[i] * pb[i]);
  return sum;
}

void AppearanceIdentity::configure(double fraction, double sampling) {
  fraction_ = fraction;
  sampling_ = sampling;
  reference_.release();
  mean_.reset();
}

AppearanceIdentity::Candidate AppearanceIdentity::measure(const cv::Mat& bgr, const cv::Rect& box) const {
  Candidate c;
  c.hist = cv::Mat::zeros(1, kBins * kBins * kIntensityBins, CV_64FC1);
  const cv::Rect inside = box & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (inside.empty()) return c;
  // min_intensity 0: as in the colour model of the combined graph, a dark pixel is the lowest
  // intensity level, not noise (only R + G + B = 0, which has no chromaticity, is left out).
  const cv::Mat index = rgi_bin_index(bgr(inside), kBins, kIntensityBins, 0);
  double* h = c.hist.ptr<double>();
  int n = 0;
  for (int y = 0; y < index.rows; ++y) {
    const int* row = index.ptr<int>(y);
    for (int x = 0; x < index.cols; ++x)
      if (row[x] >= 0) ++h[row[x]], ++n;
  }
  c.pixels = n;
  if (n > 0) c.hist /= n;
  if (!reference_.empty()) c.similarity = bhattacharyya_coefficient(c.hist, reference_);
  return c;
}

bool AppearanceIdentity::passes(const Candidate& c) const { return passes_ratio(c) && passes_sampling(c); }

bool AppearanceIdentity::passes_ratio(const Candidate& c) const {
  return fraction_ <= 0 || !mean_ || c.similarity >= fraction_ * *mean_;
}

bool AppearanceIdentity::passes_sampling(const Candidate& c) const {
  if (sampling_ <= 0 || reference_.empty()) return true;
  if (c.pixels == 0) return false;  // a black box has no appearance to be the person's
  const double expected = (reference_bins_ - 1) / 8.0 * (1.0 / c.pixels + 1.0 / reference_pixels_);
  return 1 - c.similarity <= sampling_ * expected;
}

void AppearanceIdentity::learn(const Candidate& c, bool clear) {
  if (!enabled() || c.hist.empty()) return;
  if (reference_.empty()) {
    reference_ = c.hist.clone();  // the startup region: the person by definition
    reference_pixels_ = std::max(c.pixels, 1);
    reference_bins_ = std::max(cv::countNonZero(reference_), 2);
    return;
  }
  // The yardstick follows every accepted detection: it is what "recently" means, and a slow
  // change of the person's own look (turning, light) lowers it with the similarity. The reference
  // learns only from clear ones, so that a partial occluder never enters the person's appearance.
  mean_ = mean_ ? (1 - kLearnRate) * *mean_ + kLearnRate * c.similarity : c.similarity;
  if (!clear) return;
  reference_ = (1 - kLearnRate) * reference_ + kLearnRate * c.hist;
}

}  // namespace fovea::ops
