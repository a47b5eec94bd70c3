#pragma once
// NCC chromaticity for the r–g histogram model and its backprojection (paper §4.1.2), so that the
// model and every frame are binned by the same code.

#include <opencv2/core.hpp>

namespace fovea::ops {

// Upper bound of both histogram axes. calcHist's upper bounds are exclusive (DESIGN §14,
// opencv #504): with 1.0 a pure red pixel (r = 1) would fall out of the histogram.
inline constexpr float kChromaUpper = 1.0f + 1e-6f;

// (r, g) = (R, G) / (R + G + B) as CV_32FC2, and `valid` = 255 where R + G + B >= 3·min_intensity
// (and > 0): darker pixels have no meaningful chromaticity.
void rg_chromaticity(const cv::Mat& bgr, int min_intensity, cv::Mat& rg, cv::Mat& valid);

// Channels and ranges for calcHist / calcBackProject over an rg image.
struct RgHistogramAxes {
  int channels[2] = {0, 1};
  float range[2] = {0.0f, kChromaUpper};
  const float* ranges[2] = {range, range};
};

}  // namespace fovea::ops
