#pragma once
// The robot's outline on the floor, in the base frame (REP 103: x forward, y left, m): a circle
// about the base origin or a simple polygon around it. Motion control checks it against laser
// points along every trajectory; it may change at run time (the robot carrying an object has a
// new shape).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/packet.hpp"

namespace fovea::hw {

class Footprint {
 public:
  using Vec2 = Eigen::Vector2d;

  static Footprint circle(double radius);
  // At least three vertices in order (either sense), no crossing edges, the base origin (the
  // centre of rotation) inside. Throws std::invalid_argument saying what is wrong.
  static Footprint polygon(std::vector<Vec2> vertices);
  // A parameter value: "robot" (a circle of `robot_radius`), a number (a circle of that radius)
  // or [[x, y], ...] (a polygon). Throws std::invalid_argument with the sentence for the user.
  static Footprint from_json(const json& value, double robot_radius);

  // Signed distance (m) from p to the outline: > 0 outside, < 0 inside.
  double distance(const Vec2& p) const;
  // The smallest circle about the origin that holds the footprint (what a turn on the spot sweeps).
  double circumscribed_radius() const { return circumscribed_; }
  // Half the width of the lane the footprint sweeps driving straight ahead (max |y|).
  double half_width() const { return half_width_; }
  bool is_circle() const { return vertices_.empty(); }
  const std::vector<Vec2>& vertices() const { return vertices_; }
  bool operator==(const Footprint& o) const { return radius_ == o.radius_ && vertices_ == o.vertices_; }

 private:
  double radius_ = 0;  // circle
  std::vector<Vec2> vertices_;
  double circumscribed_ = 0, half_width_ = 0;
};

}  // namespace fovea::hw
