#include "operators/blob/hull.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace fovea::ops {

namespace {

// For the rays along one axis through the pixel centres start + k + ½ (k < count): the hull edge
// each ray leaves through on its low side and on its high side. Axis 0: vertical rays through
// columns, low = the upper edge (smaller y); axis 1: horizontal rays through rows, low = the left
// edge. The hull's corners lie on whole pixel coordinates, so a centre is never on a corner.
struct Exits {
  std::vector<int> low, high;  // edge index (from hull[i] to hull[i + 1]); −1: the ray misses the hull
};
Exits exits(const std::vector<cv::Point>& hull, int axis, int start, int count) {
  const auto n = static_cast<size_t>(count);
  Exits e{std::vector<int>(n, -1), std::vector<int>(n, -1)};
  std::vector<double> low(n, std::numeric_limits<double>::infinity()), high(n, -low[0]);
  for (size_t i = 0; i < hull.size(); ++i) {
    const cv::Point a = hull[i], b = hull[(i + 1) % hull.size()];
    const double a0 = axis == 0 ? a.x : a.y, a1 = axis == 0 ? a.y : a.x;
    const double b0 = axis == 0 ? b.x : b.y, b1 = axis == 0 ? b.y : b.x;
    if (a0 == b0) continue;  // along the rays: no ray crosses it
    const int first = std::max(0, static_cast<int>(std::ceil(std::min(a0, b0) - start - 0.5)));
    const int last = std::min(count - 1, static_cast<int>(std::floor(std::max(a0, b0) - start - 0.5)));
    for (int k = first; k <= last; ++k) {
      const double t = start + k + 0.5, v = a1 + (t - a0) * (b1 - a1) / (b0 - a0);
      const auto at = static_cast<size_t>(k);
      if (v < low[at]) low[at] = v, e.low[at] = static_cast<int>(i);
      if (v > high[at]) high[at] = v, e.high[at] = static_cast<int>(i);
    }
  }
  return e;
}

double distance_to_edge(const std::vector<cv::Point>& hull, int edge, double x, double y) {
  if (edge < 0) return 0;
  const cv::Point a = hull[static_cast<size_t>(edge)], b = hull[(static_cast<size_t>(edge) + 1) % hull.size()];
  const double dx = b.x - a.x, dy = b.y - a.y;
  return std::abs(dx * (y - a.y) - dy * (x - a.x)) / std::hypot(dx, dy);
}

}  // namespace

HullShape hull_shape(const std::vector<const ComponentRun*>& runs, const std::array<int, 4>& box) {
  const int x0 = box[0], y0 = box[1], w = box[2], h = box[3];
  std::vector<int> left(static_cast<size_t>(h), INT_MAX), right(static_cast<size_t>(h), INT_MIN);
  std::vector<int> top(static_cast<size_t>(w), INT_MAX), bottom(static_cast<size_t>(w), INT_MIN);
  for (const ComponentRun* r : runs) {
    const auto row = static_cast<size_t>(r->y - y0);
    left[row] = std::min(left[row], r->s);
    right[row] = std::max(right[row], r->e);
    for (int x = r->s; x < r->e; ++x) {
      const auto c = static_cast<size_t>(x - x0);
      top[c] = std::min(top[c], r->y);
      bottom[c] = std::max(bottom[c], r->y + 1);
    }
  }
  std::vector<cv::Point> corners;
  corners.reserve(4 * left.size());
  for (size_t row = 0; row < left.size(); ++row) {
    if (left[row] > right[row]) continue;
    const int y = y0 + static_cast<int>(row);
    corners.insert(corners.end(), {{left[row], y}, {right[row], y}, {left[row], y + 1}, {right[row], y + 1}});
  }
  std::vector<cv::Point> hull;
  cv::convexHull(corners, hull);
  HullShape s{cv::contourArea(hull), 0};
  if (hull.size() < 3) return s;
  const Exits cols = exits(hull, 0, x0, w), rows = exits(hull, 1, y0, h);
  for (size_t c = 0; c < top.size(); ++c) {
    if (top[c] > bottom[c]) continue;
    const double x = x0 + static_cast<double>(c) + 0.5;
    s.notch = std::max(
        {s.notch, distance_to_edge(hull, cols.low[c], x, top[c]), distance_to_edge(hull, cols.high[c], x, bottom[c])});
  }
  for (size_t row = 0; row < left.size(); ++row) {
    if (left[row] > right[row]) continue;
    const double y = y0 + static_cast<double>(row) + 0.5;
    s.notch = std::max({s.notch, distance_to_edge(hull, rows.low[row], left[row], y),
                        distance_to_edge(hull, rows.high[row], right[row], y)});
  }
  return s;
}

}  // namespace fovea::ops
