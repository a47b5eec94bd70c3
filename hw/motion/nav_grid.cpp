#include "hw/motion/nav_grid.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace fovea::hw {

namespace {
constexpr uint8_t kHit = 2, kOccupied = 2, kMaxEvidence = 6;
constexpr double kGrowMargin = 1.0;  // m added beyond what must fit, so the grid rarely reallocates
constexpr float kPenalty = 3.0f;     // a cell at the lethal edge costs 1 + kPenalty per metre
}  // namespace

NavGrid::NavGrid(double cell, double max_extent) : cell_(cell), max_extent_(max_extent) {}

NavGrid::Vec2 NavGrid::centre(int cx, int cy) const { return {ox_ + (cx + 0.5) * cell_, oy_ + (cy + 0.5) * cell_}; }

bool NavGrid::cell_of(const Vec2& p, int& cx, int& cy) const {
  double fx = std::floor((p.x() - ox_) / cell_), fy = std::floor((p.y() - oy_) / cell_);
  if (!(fx >= 0 && fy >= 0 && fx < w_ && fy < h_)) return false;
  cx = static_cast<int>(fx);
  cy = static_cast<int>(fy);
  return true;
}

void NavGrid::grow(double x0, double y0, double x1, double y1) {
  if (w_ > 0) {
    if (x0 >= ox_ && y0 >= oy_ && x1 < ox_ + w_ * cell_ && y1 < oy_ + h_ * cell_) return;
    x0 = std::min(x0, ox_);
    y0 = std::min(y0, oy_);
    x1 = std::max(x1, ox_ + w_ * cell_);
    y1 = std::max(y1, oy_ + h_ * cell_);
  }
  x0 -= kGrowMargin, y0 -= kGrowMargin, x1 += kGrowMargin, y1 += kGrowMargin;
  // Never beyond max_extent a side: keep the part nearest to what the grid held (or the request).
  double cx = w_ > 0 ? ox_ + w_ * cell_ / 2 : (x0 + x1) / 2, cy = h_ > 0 ? oy_ + h_ * cell_ / 2 : (y0 + y1) / 2;
  x0 = std::max(x0, cx - max_extent_ / 2), x1 = std::min(x1, cx + max_extent_ / 2);
  y0 = std::max(y0, cy - max_extent_ / 2), y1 = std::min(y1, cy + max_extent_ / 2);
  double nox = std::floor(x0 / cell_) * cell_, noy = std::floor(y0 / cell_) * cell_;  // cells stay aligned
  int nw = static_cast<int>(std::ceil((x1 - nox) / cell_)), nh = static_cast<int>(std::ceil((y1 - noy) / cell_));
  if (w_ > 0 && nox == ox_ && noy == oy_ && nw == w_ && nh == h_) return;
  std::vector<uint8_t> ev(static_cast<size_t>(nw) * static_cast<size_t>(nh), 0);
  std::vector<uint32_t> hit(ev.size(), 0), missed(ev.size(), 0);
  int dx = static_cast<int>(std::lround((ox_ - nox) / cell_)), dy = static_cast<int>(std::lround((oy_ - noy) / cell_));
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) {
      int X = x + dx, Y = y + dy;
      if (X < 0 || Y < 0 || X >= nw || Y >= nh) continue;
      size_t to = static_cast<size_t>(Y) * static_cast<size_t>(nw) + static_cast<size_t>(X);
      ev[to] = evidence_[index(x, y)];
      hit[to] = hit_in_scan_[index(x, y)];
      missed[to] = missed_in_scan_[index(x, y)];
    }
  evidence_ = std::move(ev);
  hit_in_scan_ = std::move(hit);
  missed_in_scan_ = std::move(missed);
  ox_ = nox, oy_ = noy, w_ = nw, h_ = nh;
  ++version_;  // cell indices moved: the navigation function must be recomputed
}

bool NavGrid::include(const Vec2& c, double r) {
  grow(c.x() - r, c.y() - r, c.x() + r, c.y() + r);
  int ax, ay, bx, by;
  return cell_of(c - Vec2(r, r), ax, ay) && cell_of(c + Vec2(r, r), bx, by);
}

void NavGrid::miss(int cx, int cy) {
  size_t i = index(cx, cy);
  // This sweep's own hits stay, and a cell loses at most one step per sweep however many beams
  // cross it (beams grazing a wall cross the cells of its face).
  if (hit_in_scan_[i] == scan_ || missed_in_scan_[i] == scan_ || evidence_[i] == 0) return;
  missed_in_scan_[i] = scan_;
  if (evidence_[i]-- == kOccupied) ++version_;
}

void NavGrid::add_scan(const Vec2& origin, std::span<const Vec2> ends, std::span<const uint8_t> hit) {
  double x0 = origin.x(), y0 = origin.y(), x1 = x0, y1 = y0;
  // Only hits make the grid grow: unknown counts as free, so a beam into the open adds nothing
  // beyond the grid's edge (it still clears the cells it crosses inside).
  for (size_t i = 0; i < ends.size(); ++i) {
    if (!hit[i]) continue;
    const Vec2& e = ends[i];
    x0 = std::min(x0, e.x()), y0 = std::min(y0, e.y());
    x1 = std::max(x1, e.x()), y1 = std::max(y1, e.y());
  }
  grow(x0, y0, x1, y1);
  ++scan_;
  for (size_t i = 0; i < ends.size(); ++i) {  // evidence for what the beams hit, once per cell
    int cx, cy;
    if (!hit[i] || !cell_of(ends[i], cx, cy) || hit_in_scan_[index(cx, cy)] == scan_) continue;
    hit_in_scan_[index(cx, cy)] = scan_;
    uint8_t& e = evidence_[index(cx, cy)];
    bool was = e >= kOccupied;
    e = static_cast<uint8_t>(std::min<int>(kMaxEvidence, e + kHit));
    if (!was && e >= kOccupied) ++version_;
  }
  int sx, sy;
  if (!cell_of(origin, sx, sy)) return;
  for (size_t i = 0; i < ends.size(); ++i) {
    // Amanatides–Woo traversal of the cells the beam crosses, the end cell excluded.
    Vec2 d = ends[i] - origin;
    int cx = sx, cy = sy, ex, ey;
    bool end_inside = cell_of(ends[i], ex, ey);
    int stx = d.x() > 0 ? 1 : -1, sty = d.y() > 0 ? 1 : -1;
    double tdx = d.x() != 0 ? cell_ / std::abs(d.x()) : INFINITY, tdy = d.y() != 0 ? cell_ / std::abs(d.y()) : INFINITY;
    Vec2 c0 = centre(cx, cy);
    double tx = d.x() != 0 ? (c0.x() + stx * cell_ / 2 - origin.x()) / d.x() : INFINITY;
    double ty = d.y() != 0 ? (c0.y() + sty * cell_ / 2 - origin.y()) / d.y() : INFINITY;
    for (;;) {
      if (end_inside && cx == ex && cy == ey) break;
      miss(cx, cy);
      if (std::min(tx, ty) >= 1) break;
      if (tx < ty) cx += stx, tx += tdx;
      else cy += sty, ty += tdy;
      if (cx < 0 || cy < 0 || cx >= w_ || cy >= h_) break;
    }
  }
}

bool NavGrid::plan(const Vec2& goal, double reach, double lethal, double soft) {
  if (planned_ && planned_version_ == version_ && goal == goal_ && reach == reach_ && lethal == lethal_ &&
      soft == soft_ && planned_w_ == w_ && planned_h_ == h_)
    return goal_region_ok_;
  planned_ = true;
  planned_version_ = version_, goal_ = goal, reach_ = reach, lethal_ = lethal, soft_ = soft;
  planned_w_ = w_, planned_h_ = h_;
  size_t n = evidence_.size();
  cost_.assign(n, INFINITY);
  forbidden_.assign(n, 1);
  goal_region_ok_ = false;
  if (n == 0) return false;
  // Distance (cells) from every cell centre to the nearest occupied cell centre.
  cv::Mat free(h_, w_, CV_8U), dist;
  for (size_t i = 0; i < n; ++i) free.data[i] = evidence_[i] >= kOccupied ? 0 : 255;
  cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  penalty_.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    double d = dist.ptr<float>()[i] * cell_;
    forbidden_[i] = d < lethal ? 1 : 0;
    if (forbidden_[i]) penalty_[i] = kPenalty;
    else if (d < soft) penalty_[i] = kPenalty * static_cast<float>((soft - d) / (soft - lethal));
  }
  // Dijkstra on a hand-written binary heap over raw arrays: std::priority_queue costs ten times
  // as much in the unoptimised Debug and sanitizer builds the tests run in.
  struct Item {
    float cost;
    uint32_t cell;
  };
  std::vector<Item> heap(n + 16);
  size_t size = 0;
  auto push = [&heap, &size](float c, uint32_t cell) {
    if (size == heap.size()) heap.resize(2 * size);
    Item* h = heap.data();
    size_t i = size++;
    while (i > 0 && h[(i - 1) / 2].cost > c) {
      h[i] = h[(i - 1) / 2];
      i = (i - 1) / 2;
    }
    h[i] = {c, cell};
  };
  auto pop = [&heap, &size]() {
    Item* h = heap.data();
    Item top = h[0], last = h[--size];
    size_t i = 0;
    for (;;) {
      size_t c = 2 * i + 1;
      if (c >= size) break;
      if (c + 1 < size && h[c + 1].cost < h[c].cost) ++c;
      if (h[c].cost >= last.cost) break;
      h[i] = h[c];
      i = c;
    }
    if (size > 0) h[i] = last;
    return top;
  };
  float* cost = cost_.data();
  const uint8_t* forbidden = forbidden_.data();
  const float* pen = penalty_.data();
  const double goal_x = goal.x(), goal_y = goal.y();
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) {
      size_t i = index(x, y);
      double gx = ox_ + (x + 0.5) * cell_ - goal_x, gy = oy_ + (y + 0.5) * cell_ - goal_y;
      if (forbidden[i] || gx * gx + gy * gy > reach * reach) continue;
      cost[i] = 0;
      push(0.f, static_cast<uint32_t>(i));
      goal_region_ok_ = true;
    }
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const auto step = static_cast<float>(cell_), diag = static_cast<float>(cell_ * std::sqrt(2.0));
  while (size > 0) {
    Item it = pop();
    if (it.cost > cost[it.cell]) continue;
    int x = static_cast<int>(it.cell % static_cast<uint32_t>(w_)), y = static_cast<int>(it.cell / static_cast<uint32_t>(w_));
    for (int k = 0; k < 8; ++k) {
      int X = x + kDx[k], Y = y + kDy[k];
      if (X < 0 || Y < 0 || X >= w_ || Y >= h_) continue;
      size_t j = static_cast<size_t>(Y) * static_cast<size_t>(w_) + static_cast<size_t>(X);
      if (forbidden[j]) continue;
      float nc = it.cost + (k < 4 ? step : diag) * (1 + pen[j]);
      if (nc < cost[j]) {
        cost[j] = nc;
        push(nc, static_cast<uint32_t>(j));
      }
    }
  }
  return goal_region_ok_;
}

double NavGrid::cost_of_cell(int cx, int cy) const {
  if (!planned_ || planned_w_ != w_ || planned_h_ != h_) return INFINITY;
  return cost_[index(cx, cy)];
}

double NavGrid::cost_at(const Vec2& p) const {
  int cx, cy;
  if (!cell_of(p, cx, cy)) return INFINITY;
  double c = cost_of_cell(cx, cy);
  if (std::isfinite(c)) return c;
  int r = static_cast<int>(std::ceil(lethal_ / cell_));
  double best = INFINITY;
  for (int y = std::max(0, cy - r); y <= std::min(h_ - 1, cy + r); ++y)
    for (int x = std::max(0, cx - r); x <= std::min(w_ - 1, cx + r); ++x) {
      double d = (centre(x, y) - p).norm();
      if (d <= lethal_) best = std::min(best, cost_of_cell(x, y) + d);
    }
  return best;
}

std::optional<NavGrid::Vec2> NavGrid::carrot(const Vec2& p, double length) const {
  int cx, cy;
  if (!cell_of(p, cx, cy) || !std::isfinite(cost_at(p))) return std::nullopt;
  if (!std::isfinite(cost_of_cell(cx, cy))) {  // start from the allowed cell cost_at() used
    double best = INFINITY;
    int r = static_cast<int>(std::ceil(lethal_ / cell_)), bx = cx, by = cy;
    for (int y = std::max(0, cy - r); y <= std::min(h_ - 1, cy + r); ++y)
      for (int x = std::max(0, cx - r); x <= std::min(w_ - 1, cx + r); ++x) {
        double d = (centre(x, y) - p).norm();
        if (d <= lethal_ && cost_of_cell(x, y) + d < best) best = cost_of_cell(x, y) + d, bx = x, by = y;
      }
    cx = bx, cy = by;
  }
  // Steepest descent per metre walked (a diagonal step gains more cost but walks farther: by the
  // gain alone the way would lean to 45°).
  double walked = 0;
  while (walked < length && cost_of_cell(cx, cy) > 0) {
    int bx = cx, by = cy;
    double here = cost_of_cell(cx, cy), best = 0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        int X = cx + dx, Y = cy + dy;
        if (X < 0 || Y < 0 || X >= w_ || Y >= h_ || (dx == 0 && dy == 0)) continue;
        double slope = (here - cost_of_cell(X, Y)) / (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0);
        if (slope > best) best = slope, bx = X, by = Y;
      }
    if (bx == cx && by == cy) break;
    walked += (bx != cx && by != cy ? std::sqrt(2.0) : 1.0) * cell_;
    cx = bx, cy = by;
  }
  return centre(cx, cy);
}

double NavGrid::penalty_at(const Vec2& p) const {
  int cx, cy;
  if (!planned_ || planned_w_ != w_ || planned_h_ != h_ || !cell_of(p, cx, cy)) return 0;
  return penalty_[index(cx, cy)];
}

bool NavGrid::occupied(const Vec2& p) const {
  int cx, cy;
  return cell_of(p, cx, cy) && evidence_[index(cx, cy)] >= kOccupied;
}

void NavGrid::occupied_near(const Vec2& p, double r, std::vector<Vec2>& out) const {
  int x0, y0, x1, y1;
  if (w_ == 0) return;
  x0 = std::max(0, static_cast<int>(std::floor((p.x() - r - ox_) / cell_)));
  y0 = std::max(0, static_cast<int>(std::floor((p.y() - r - oy_) / cell_)));
  x1 = std::min(w_ - 1, static_cast<int>(std::floor((p.x() + r - ox_) / cell_)));
  y1 = std::min(h_ - 1, static_cast<int>(std::floor((p.y() + r - oy_) / cell_)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (evidence_[index(x, y)] >= kOccupied && (centre(x, y) - p).norm() <= r) out.push_back(centre(x, y));
}

}  // namespace fovea::hw
