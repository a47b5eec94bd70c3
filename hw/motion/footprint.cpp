#include "hw/motion/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fovea::hw {

namespace {

using Vec2 = Footprint::Vec2;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  Vec2 d = b - a;
  double s = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + s * d - p).norm();
}

// Proper crossing of segments ab and cd (touching end points of neighbours do not count).
bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

bool inside(const std::vector<Vec2>& poly, const Vec2& p) {
  bool in = false;  // crossing number
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 &a = poly[i], &b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

}  // namespace

Footprint Footprint::circle(double radius) {
  if (!(radius > 0) || !std::isfinite(radius)) throw std::invalid_argument("a circular footprint needs a radius > 0 m");
  Footprint f;
  f.radius_ = f.circumscribed_ = f.half_width_ = radius;
  return f;
}

Footprint Footprint::polygon(std::vector<Vec2> v) {
  if (v.size() < 3) throw std::invalid_argument("a polygon footprint needs at least three vertices [x, y]");
  for (const auto& p : v)
    if (!p.allFinite()) throw std::invalid_argument("footprint vertices must be finite numbers");
  double area2 = 0;
  for (size_t i = 0; i < v.size(); ++i) area2 += cross(v[i], v[(i + 1) % v.size()]);
  if (std::abs(area2) < 1e-6) throw std::invalid_argument("the footprint polygon has no area");
  for (size_t i = 0; i < v.size(); ++i)
    for (size_t j = i + 2; j < v.size(); ++j) {
      if (i == 0 && j == v.size() - 1) continue;  // neighbours through the closing edge
      if (segments_cross(v[i], v[i + 1], v[j], v[(j + 1) % v.size()]))
        throw std::invalid_argument("the footprint polygon's edges cross (vertices " + std::to_string(i) + "-" +
                                    std::to_string(i + 1) + " and " + std::to_string(j) + "-" +
                                    std::to_string((j + 1) % v.size()) + ")");
    }
  if (!inside(v, Vec2::Zero()))
    throw std::invalid_argument("the footprint polygon must contain the base origin (the centre of rotation)");
  Footprint f;
  for (const auto& p : v) {
    f.circumscribed_ = std::max(f.circumscribed_, p.norm());
    f.half_width_ = std::max(f.half_width_, std::abs(p.y()));
  }
  f.vertices_ = std::move(v);
  return f;
}

Footprint Footprint::from_json(const json& value, double robot_radius) {
  if (value.is_string()) {
    if (value.get<std::string>() != "robot")
      throw std::invalid_argument("expected \"robot\", a radius (m) or [[x, y], ...], got " + value.dump());
    return circle(robot_radius);
  }
  if (value.is_number()) return circle(value.get<double>());
  if (!value.is_array())
    throw std::invalid_argument("expected \"robot\", a radius (m) or [[x, y], ...], got " + value.dump());
  std::vector<Vec2> v;
  for (size_t i = 0; i < value.size(); ++i) {
    const json& p = value[i];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      throw std::invalid_argument("vertex " + std::to_string(i) + " must be [x, y] in metres, got " + p.dump());
    v.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  return polygon(std::move(v));
}

double Footprint::distance(const Vec2& p) const {
  if (is_circle()) return p.norm() - radius_;
  double d = INFINITY;
  for (size_t i = 0; i < vertices_.size(); ++i)
    d = std::min(d, segment_distance(p, vertices_[i], vertices_[(i + 1) % vertices_.size()]));
  return inside(vertices_, p) ? -d : d;
}

}  // namespace fovea::hw
