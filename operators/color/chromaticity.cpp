#include "operators/color/chromaticity.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace fovea::ops {

void rg_chromaticity(const cv::Mat& bgr, int min_intensity, cv::Mat& rg, cv::Mat& valid) {
  cv::Mat f, sum;
  bgr.convertTo(f, CV_32FC3);
  cv::transform(f, sum, cv::Matx13f(1, 1, 1));  // S = B + G + R
  cv::compare(sum, std::max(1, 3 * min_intensity) - 0.5, valid, cv::CMP_GE);
  cv::Mat inv;
  cv::divide(1.0, cv::max(sum, 1.0f), inv);  // S = 0 pixels are invalid anyway; no inf
  cv::Mat ch[3];
  cv::split(f, ch);
  cv::Mat rg_planes[2] = {ch[2].mul(inv), ch[1].mul(inv)};
  cv::merge(rg_planes, 2, rg);
}

}  // namespace fovea::ops
