#include "operators/blob/split.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace fovea::ops {

namespace {

struct Notch {
  int at;        // index into the outline
  double depth;  // pixels from the hull
};

// Whether the straight cut from a to b runs inside the outline (`filled`: the region with its
// holes filled; a dark band across an object leaves holes the cut may cross), all but a tenth of
// its pixels: the notch points sit on the outline, where rounding may step outside.
bool cut_inside(const cv::Mat& filled, cv::Point a, cv::Point b) {
  cv::LineIterator it(filled, a, b, 8);
  int inside = 0;
  for (int i = 0; i < it.count; ++i, ++it) inside += **it != 0;
  return 10 * inside >= 9 * it.count;
}

}  // namespace

std::optional<std::array<cv::Mat, 2>> cut_at_notches(const cv::Mat& region, double min_depth) {
  CV_Assert(region.type() == CV_8UC1);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(region, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return std::nullopt;
  const auto& outline = *std::max_element(contours.begin(), contours.end(),
                                          [](const auto& a, const auto& b) { return a.size() < b.size(); });
  if (outline.size() < 8) return std::nullopt;
  std::vector<int> hull;
  cv::convexHull(outline, hull, false, false);
  if (hull.size() < 3) return std::nullopt;
  std::vector<cv::Vec4i> defects;
  cv::convexityDefects(outline, hull, defects);
  std::vector<Notch> notches;
  for (const auto& d : defects)
    if (d[3] / 256.0 >= min_depth) notches.push_back({d[2], d[3] / 256.0});
  if (notches.size() < 2) return std::nullopt;

  cv::Mat filled = cv::Mat::zeros(region.size(), CV_8UC1);
  cv::drawContours(filled, std::vector<std::vector<cv::Point>>{outline}, 0, cv::Scalar(255), cv::FILLED);

  // The pair with the shortest cut for its depth.
  double best = 0;
  std::optional<std::pair<int, int>> pick;
  for (size_t i = 0; i < notches.size(); ++i)
    for (size_t j = i + 1; j < notches.size(); ++j) {
      const cv::Point a = outline[static_cast<size_t>(notches[i].at)], b = outline[static_cast<size_t>(notches[j].at)];
      const double score = (notches[i].depth + notches[j].depth) / std::max(1.0, std::hypot(a.x - b.x, a.y - b.y));
      if (score >= best && cut_inside(filled, a, b)) {
        best = score;
        pick = std::minmax(notches[i].at, notches[j].at);
      }
    }
  if (!pick) return std::nullopt;

  // One side: the outline from one notch to the other, closed by the cut; the other side: the rest.
  const auto first = outline.begin() + pick->first, last = outline.begin() + pick->second + 1;
  const std::vector<std::vector<cv::Point>> side{std::vector<cv::Point>(first, last)};
  cv::Mat a = cv::Mat::zeros(region.size(), CV_8UC1);
  cv::fillPoly(a, side, cv::Scalar(255));
  a &= region;
  cv::Mat b = region - a;  // saturating: region pixels not in a
  cv::threshold(b, b, 0, 255, cv::THRESH_BINARY);
  if (cv::countNonZero(a) == 0 || cv::countNonZero(b) == 0) return std::nullopt;
  return std::array<cv::Mat, 2>{a, b};
}

}  // namespace fovea::ops
