#pragma once
// Shared by the person-following operator tests: synthetic frames with shirts of known colour,
// and the B21's camera model for geometry tests.

#include <string>

#include <opencv2/core.hpp>

#include "operator_test_support.hpp"

namespace fovea::testing {

// A 160x120 BGR frame: a grey background with a greenish band (sensor noise σ = 3, fixed seed).
inline cv::Mat background(uint64_t seed = 7) {
  cv::Mat f(120, 160, CV_8UC3, cv::Scalar(120, 125, 118));
  f(cv::Rect(0, 90, 160, 30)) = cv::Scalar(90, 140, 100);
  cv::Mat noise(f.size(), CV_16SC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, 3);
  cv::Mat out;
  f.convertTo(out, CV_16SC3);
  out += noise;
  out.convertTo(f, CV_8UC3);
  return f;
}

// Paints a shirt (BGR colour, noise σ = 3) over `rect`; a second colour fills its lower half.
inline void paint_shirt(cv::Mat& frame, const cv::Rect& rect, const cv::Scalar& upper,
                        const cv::Scalar& lower = cv::Scalar(-1), uint64_t seed = 11) {
  cv::Mat shirt(rect.size(), CV_16SC3, upper);
  if (lower[0] >= 0) shirt(cv::Rect(0, rect.height / 2, rect.width, rect.height - rect.height / 2)) = lower;
  cv::Mat noise(rect.size(), CV_16SC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, 3);
  shirt += noise;
  shirt.convertTo(frame(rect), CV_8UC3);
}

inline json rect_json(const cv::Rect& r) { return json::array({r.x, r.y, r.width, r.height}); }

inline std::string b21() { return (std::filesystem::path(FOVEA_SOURCE_DIR) / "graphs/robots/b21.json").string(); }

// The B21's cameras (graphs/robots/b21_left.yaml, b21_right.yaml): the pixel of a point (x, y, z)
// of a camera's optical frame through its lens (k1, k2, p1, p2), as cv::projectPoints computes it.
inline cv::Point2d b21_pixel(double x, double y, double z, int camera = 0) {
  const double f = camera == 0 ? 540 : 538.5, cx = camera == 0 ? 319.5 : 321.0, cy = camera == 0 ? 239.5 : 240.5;
  const double k1 = camera == 0 ? -0.06 : -0.058, k2 = camera == 0 ? 0.012 : 0.011;
  const double p1 = camera == 0 ? 0 : 0.0004, p2 = camera == 0 ? 0 : -0.0002;
  const double xn = x / z, yn = y / z, r2 = xn * xn + yn * yn;
  const double k = 1 + k1 * r2 + k2 * r2 * r2;
  const double xd = xn * k + 2 * p1 * xn * yn + p2 * (r2 + 2 * xn * xn);
  const double yd = yn * k + p1 * (r2 + 2 * yn * yn) + 2 * p2 * xn * yn;
  return {f * xd + cx, f * yd + cy};
}

inline Blob blob_at(double x, double y, const std::string& color = "person") {
  Blob b;
  b.centroid = {x, y};
  b.bbox = {static_cast<int>(x) - 10, static_cast<int>(y) - 10, 20, 20};
  b.size = 400;
  b.color = color;
  return b;
}

}  // namespace fovea::testing
