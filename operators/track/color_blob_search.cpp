// track.color_blob (color_blob.hpp): finding the person's blob in a probability image: the
// largest region, and mean-shift from the prediction, the startup region or that region.
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "operators/track/color_blob.hpp"

namespace fovea::ops {

namespace {

// Blob features from the moments of a region whose bounding box is `box` (image coordinates).
Blob blob_from(const cv::Moments& m, const cv::Rect& box, double size) {
  Blob b;
  b.bbox = {box.x, box.y, box.width, box.height};
  b.centroid = {box.x + m.m10 / m.m00, box.y + m.m01 / m.m00};
  b.size = size;
  // Second moments: axes from the eigenvalues of the covariance (DESIGN §13: major/minor ratio).
  const double a = m.mu20 / m.m00, c = m.mu02 / m.m00, bb = m.mu11 / m.m00;
  const double root = std::sqrt(4 * bb * bb + (a - c) * (a - c));
  const double major = (a + c + root) / 2, minor = (a + c - root) / 2;
  b.eccentricity = minor > 1e-12 ? std::sqrt(major / minor) : std::numeric_limits<double>::infinity();
  b.theta = 0.5 * std::atan2(2 * bb, a - c);
  b.fill = static_cast<double>(box.area()) / std::max(size, 1.0);
  return b;
}

}  // namespace

std::optional<Blob> ColorBlobTracker::largest_blob(const cv::Mat& mask) const {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  // Label numbers depend on OpenCV's algorithm (DESIGN §14): break ties by position, not label.
  int best = 0;
  auto key = [&](int i) {
    return std::make_tuple(stats.at<int>(i, cv::CC_STAT_AREA), -stats.at<int>(i, cv::CC_STAT_TOP),
                           -stats.at<int>(i, cv::CC_STAT_LEFT));
  };
  for (int i = 1; i < n; ++i)
    if (best == 0 || key(i) > key(best)) best = i;
  if (best == 0 || stats.at<int>(best, cv::CC_STAT_AREA) < min_pixels_) return std::nullopt;
  const cv::Rect box(stats.at<int>(best, cv::CC_STAT_LEFT), stats.at<int>(best, cv::CC_STAT_TOP),
                     stats.at<int>(best, cv::CC_STAT_WIDTH), stats.at<int>(best, cv::CC_STAT_HEIGHT));
  const cv::Mat region = labels(box) == best;
  return blob_from(cv::moments(region, true), box, stats.at<int>(best, cv::CC_STAT_AREA));
}

std::optional<Blob> ColorBlobTracker::mean_shift(const cv::Mat& prob) {
  const cv::Rect frame(0, 0, prob.cols, prob.rows);
  if (last_ && !lost_) {
    return settle(prob, tracking_window(predicted(), frame), occlusion_ * mean_mass_, iterations_);
  }
  if (!last_ && start_ && !(*start_ & frame).empty())
    return settle(prob, *start_ & frame, 0, iterations_);  // the first frame: where the model was built
  if (redetect_near_ && last_) {
    bool only_here = false;
    if (auto b = near_loss(prob, only_here)) return b;
    if (only_here) return std::nullopt;
  }
  // No track: the largest region of non-zero probability seeds the window.
  auto seed = largest_blob(prob > 0);
  if (!seed) return std::nullopt;
  return settle(prob, seed_window(*seed, frame), redetect_mass_ * mean_mass_, iterations_);
}

std::optional<Blob> ColorBlobTracker::near_loss(const cv::Mat& prob, bool& only_here) {
  // The prediction of the frame of the loss (lost_frames + 1 misses), not extrapolated further.
  const cv::Point2d at(last_->centroid[0], last_->centroid[1]);
  const cv::Point2d c = motion_ ? at + velocity_ * (lost_frames_ + 1) : at;
  // As many frames as the loss took, then the whole image as well.
  only_here = missed_ < 2 * (lost_frames_ + 1);
  return settle(prob, tracking_window(c, cv::Rect(0, 0, prob.cols, prob.rows)), redetect_mass_ * mean_mass_,
                iterations_);
}

cv::Rect ColorBlobTracker::tracking_window(const cv::Point2d& c, const cv::Rect& frame) const {
  const double w = std::max(8.0, last_->bbox[2] * window_), h = std::max(8.0, last_->bbox[3] * window_);
  return cv::Rect(cvRound(c.x - w / 2), cvRound(c.y - h / 2), cvRound(w), cvRound(h)) & frame;
}

cv::Rect ColorBlobTracker::seed_window(const Blob& seed, const cv::Rect& frame) const {
  if (!fixed_size_) return cv::Rect(seed.bbox[0], seed.bbox[1], seed.bbox[2], seed.bbox[3]);
  const double w = start_->width * window_, h = start_->height * window_;
  return cv::Rect(cvRound(seed.centroid[0] - w / 2), cvRound(seed.centroid[1] - h / 2), cvRound(w), cvRound(h)) & frame;
}

std::optional<Blob> ColorBlobTracker::settle(const cv::Mat& prob, cv::Rect window, double min_mass, int steps) {
  const cv::Rect frame(0, 0, prob.cols, prob.rows);
  // Mean-shift (cv::meanShift lives in opencv_video, which this library does not link): move the
  // window to the weighted centre of gravity of what it covers until it moves less than a pixel.
  for (int i = 0; i < steps && !window.empty(); ++i) {
    const cv::Moments m = cv::moments(prob(window), false);
    if (m.m00 <= 0) return std::nullopt;
    const int dx = cvRound(m.m10 / m.m00 - (window.width - 1) / 2.0);
    const int dy = cvRound(m.m01 / m.m00 - (window.height - 1) / 2.0);
    const cv::Rect moved = cv::Rect(window.x + dx, window.y + dy, window.width, window.height) & frame;
    if (moved == window) break;
    window = moved;
  }
  if (window.empty()) return std::nullopt;
  const cv::Mat in_window = prob(window);
  const int support = cv::countNonZero(in_window);
  if (support < min_pixels_) return std::nullopt;
  cv::Rect box = cv::boundingRect(in_window) + window.tl();
  if (fixed_size_) {
    // The region's size about the weighted centre of what the converged window covers.
    const cv::Moments m = cv::moments(in_window, false);
    const double cx = window.x + m.m10 / m.m00, cy = window.y + m.m01 / m.m00;
    const cv::Rect fixed(cvRound(cx - start_->width / 2.0), cvRound(cy - start_->height / 2.0), start_->width,
                         start_->height);
    box = fixed & frame;
    if (box.empty() || cv::countNonZero(prob(box)) == 0) return std::nullopt;
    const cv::Moments bm = cv::moments(prob(box), false);
    mass_ = bm.m00;
    if (mass_ < min_mass) return std::nullopt;  // hidden, or too weak to be the person
    Blob b = blob_from(bm, box, support);
    b.bbox = {fixed.x, fixed.y, fixed.width, fixed.height};
    return b;
  }
  Blob b = blob_from(cv::moments(prob(box), false), box, support);
  return b;
}

}  // namespace fovea::ops
