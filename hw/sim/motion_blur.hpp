#pragma once
// Motion blur as the renderer applies it: the image averaged along the image motion of its centre
// pixel over the exposure, a straight anti-aliased line of up to 61 pixels (the kernel cv::line
// draws). The kernel has only a few dozen non-zero taps, so it is applied tap by tap, sixteen
// bytes at a time in 16-bit fixed point (weights in 1/256, summing to 256: a sum never overflows),
// instead of cv::filter2D, which switches to a DFT above 11×11 and then takes 20–30 ms a frame.
//
// Header-only and included by renderer.cpp alone, for the same reason as raster.hpp.

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>  // cv::line

namespace fovea::sim::blur {

constexpr double kMaxLength = 60;  // pixels; longer motion is blurred this much

struct Tap {
  int dx, dy;       // source offset (pixels)
  uint16_t weight;  // of 256
};

// The taps of a line of length |motion| (at most kMaxLength) along `motion`, centred.
inline std::vector<Tap> line_taps(const Eigen::Vector2d& motion) {
  const double len = motion.norm(), drawn = std::min(len, kMaxLength);
  const int k = 2 * static_cast<int>(std::ceil(drawn / 2)) + 1;
  cv::Mat kernel = cv::Mat::zeros(k, k, CV_32F);
  const cv::Point2d c(k / 2, k / 2), half = cv::Point2d(motion.x(), motion.y()) * (drawn / len / 2);
  cv::line(kernel, c - half, c + half, cv::Scalar(1), 1, cv::LINE_AA);
  const double total = cv::sum(kernel)[0];
  // Weights in 1/256 by largest remainder: they sum to 256 exactly and stay symmetric.
  struct Share {
    int dx, dy, whole;
    double rest;
  };
  std::vector<Share> shares;
  int sum = 0;
  for (int y = 0; y < k; ++y)
    for (int x = 0; x < k; ++x) {
      const double w = 256 * kernel.at<float>(y, x) / total;
      if (w <= 0) continue;
      shares.push_back({x - k / 2, y - k / 2, static_cast<int>(w), w - std::floor(w)});
      sum += shares.back().whole;
    }
  std::vector<size_t> order(shares.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  // Equal remainders (a long line's taps are all alike) go to the taps nearest the centre first,
  // so the line keeps its centre.
  auto key = [&](size_t i) {
    return std::pair{-std::lround(shares[i].rest * 64), std::abs(shares[i].dx) + std::abs(shares[i].dy)};
  };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return key(a) < key(b); });
  for (size_t i = 0; sum < 256; ++i, ++sum) ++shares[order[i % order.size()]].whole;
  std::vector<Tap> taps;
  for (const auto& s : shares)
    if (s.whole > 0) taps.push_back({s.dx, s.dy, static_cast<uint16_t>(s.whole)});
  return taps;
}

// BGR8 `img` blurred by `taps`, the border replicated (columns by a padded copy, rows by
// clamping the row each tap reads).
inline cv::Mat blurred(const cv::Mat& img, const std::vector<Tap>& taps) {
  if (taps.size() == 1) return img;  // under a pixel of motion: one tap of weight 256
  int pad = 0;
  for (const Tap& t : taps) pad = std::max(pad, std::abs(t.dx));
  cv::Mat src;
  cv::copyMakeBorder(img, src, 0, 0, pad, pad, cv::BORDER_REPLICATE);
  const int n = img.cols * 3;
  cv::Mat out(img.size(), img.type());
  cv::parallel_for_(cv::Range(0, img.rows), [&](const cv::Range& rows) {
    std::vector<const uint8_t*> from(taps.size());  // where each tap reads this row's first byte
    for (int row = rows.start; row < rows.end; ++row) {
      for (size_t k = 0; k < taps.size(); ++k)
        from[k] = src.ptr<uint8_t>(std::clamp(row + taps[k].dy, 0, img.rows - 1)) + 3 * (pad + taps[k].dx);
      uint8_t* dst = out.ptr<uint8_t>(row);
      int j = 0;
      for (; j + 16 <= n; j += 16) {
        cv::v_uint16x8 a0 = cv::v_setzero_u16(), a1 = cv::v_setzero_u16();
        for (size_t k = 0; k < taps.size(); ++k) {
          cv::v_uint16x8 b0, b1;
          cv::v_expand(cv::v_load(from[k] + j), b0, b1);
          const cv::v_uint16x8 weight = cv::v_setall_u16(taps[k].weight);
          a0 = a0 + cv::v_mul_wrap(b0, weight), a1 = a1 + cv::v_mul_wrap(b1, weight);
        }
        cv::v_store(dst + j, cv::v_rshr_pack<8>(a0, a1));  // (sum + 128) >> 8, saturated
      }
      for (; j < n; ++j) {
        unsigned sum = 0;
        for (size_t k = 0; k < taps.size(); ++k) sum += taps[k].weight * from[k][j];
        dst[j] = static_cast<uint8_t>((sum + 128) >> 8);
      }
    }
  });
  return out;
}

}  // namespace fovea::sim::blur
