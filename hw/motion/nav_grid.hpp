#pragma once
// The global layer of motion control: a coarse occupancy grid in the odometry frame accumulated
// from laser scans, and a navigation function on it (Dijkstra from the goal over the cells the
// footprint's centre may occupy). The dynamic window follows its descent around obstacles that a
// purely local method would run into (a goal behind a wall), and no path in the grid is the
// global half of `motion.no_path`.
//
// Cells never seen count as free: the robot plans optimistically through unknown space and
// learns better as the laser sees more. A cell's evidence rises by 2 per scan that ends a beam in
// it and falls by 1 per scan with a beam that crosses it (occupied at ≥ 2, capped at 6), so a person who
// walked away is forgotten after a few scans while a wall seen at grazing angles stays.
//
// Deterministic; grows (with a 1 m margin) to hold the robot, the goal and what the laser hit,
// up to `max_extent` metres a side. Beyond its edge there is no way (a path may still go round
// through the margin).

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace fovea::hw {

class NavGrid {
 public:
  using Vec2 = Eigen::Vector2d;

  explicit NavGrid(double cell = 0.05, double max_extent = 80);

  // One sweep: `origin` is the laser in the odometry frame, `ends` where each beam stopped (a hit
  // when hit[i], else the end of its range), all in the odometry frame.
  void add_scan(const Vec2& origin, std::span<const Vec2> ends, std::span<const uint8_t> hit);
  // Makes sure the grid holds a disc (the robot, the goal); false when it would exceed max_extent.
  bool include(const Vec2& centre, double radius);

  // Recomputes the navigation function when the map or any argument changed: cells nearer than
  // `lethal` (m) to an occupied cell are forbidden to the footprint's centre, cells nearer than
  // `soft` cost more (paths keep room to turn), the goal region is every allowed cell within
  // `reach` of `goal`. Returns false when the goal region holds no allowed cell.
  bool plan(const Vec2& goal, double reach, double lethal, double soft);
  // Path cost (m, weighted) from p to the goal region; +inf without a path. From a forbidden
  // cell (the robot grazing an inflated wall, or a grown footprint) the nearest allowed cell
  // within `lethal` counts, plus the distance to it.
  double cost_at(const Vec2& p) const;
  // The point `length` m down the navigation function from p (or where it reaches the goal
  // region); nullopt without a path.
  std::optional<Vec2> carrot(const Vec2& p, double length) const;
  // Extra cost per metre the navigation function charges at p for being near an obstacle.
  double penalty_at(const Vec2& p) const;

  bool occupied(const Vec2& p) const;
  // Centres of occupied cells within r of p (what the laser saw before and no longer sees).
  void occupied_near(const Vec2& p, double r, std::vector<Vec2>& out) const;
  double cell() const { return cell_; }
  int width() const { return w_; }
  int height() const { return h_; }
  uint64_t version() const { return version_; }  // + 1 whenever a cell turns occupied or free

 private:
  bool cell_of(const Vec2& p, int& cx, int& cy) const;
  Vec2 centre(int cx, int cy) const;
  size_t index(int cx, int cy) const { return static_cast<size_t>(cy) * static_cast<size_t>(w_) + cx; }
  void miss(int cx, int cy);
  void grow(double x0, double y0, double x1, double y1);
  double cost_of_cell(int cx, int cy) const;

  double cell_, max_extent_;
  double ox_ = 0, oy_ = 0;  // odometry position of cell (0, 0)'s corner
  int w_ = 0, h_ = 0;
  std::vector<uint8_t> evidence_;
  std::vector<uint32_t> hit_in_scan_, missed_in_scan_;  // the sweep that last hit / crossed the cell
  uint32_t scan_ = 0;
  uint64_t version_ = 0;
  // The navigation function and what it was computed for.
  std::vector<float> cost_;
  std::vector<uint8_t> forbidden_;
  std::vector<float> penalty_;
  bool planned_ = false;
  uint64_t planned_version_ = 0;
  Vec2 goal_ = Vec2::Zero();
  double reach_ = 0, lethal_ = 0, soft_ = 0;
  int planned_w_ = 0, planned_h_ = 0;
  bool goal_region_ok_ = false;
};

}  // namespace fovea::hw
