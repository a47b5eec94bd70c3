#include "hw/sim/scene.hpp"

#include <algorithm>
#include <cmath>

namespace fovea::sim {

using V3 = Eigen::Vector3f;

void Primitive::finish() {
  switch (shape) {
    case Shape::sphere:
      lo = c - V3::Constant(r);
      hi = c + V3::Constant(r);
      break;
    case Shape::cylinder:
      lo = c - V3(r, r, 0);
      hi = c + V3(r, r, h);
      break;
    case Shape::box: {
      float ex = std::abs(cos_yaw) * half.x() + std::abs(sin_yaw) * half.y();
      float ey = std::abs(sin_yaw) * half.x() + std::abs(cos_yaw) * half.y();
      lo = c - V3(ex, ey, half.z());
      hi = c + V3(ex, ey, half.z());
      break;
    }
  }
}

bool Primitive::intersect(const V3& o, const V3& d, float tmin, float& t) const {
  switch (shape) {
    case Shape::sphere: {
      V3 oc = o - c;
      float a = d.squaredNorm(), b = oc.dot(d), cc = oc.squaredNorm() - r * r;
      float disc = b * b - a * cc;
      if (disc < 0) return false;
      float s = std::sqrt(disc);
      float t0 = (-b - s) / a;
      if (t0 > tmin) return t = t0, true;
      float t1 = (-b + s) / a;
      if (t1 > tmin) return t = t1, true;
      return false;
    }
    case Shape::cylinder: {
      float best = INFINITY;
      float ox = o.x() - c.x(), oy = o.y() - c.y();
      float a = d.x() * d.x() + d.y() * d.y();
      if (a > 1e-12f) {
        float b = ox * d.x() + oy * d.y(), cc = ox * ox + oy * oy - r * r;
        float disc = b * b - a * cc;
        if (disc >= 0) {
          float s = std::sqrt(disc);
          for (float ti : {(-b - s) / a, (-b + s) / a}) {
            float z = o.z() + ti * d.z();
            if (ti > tmin && z >= c.z() && z <= c.z() + h) {
              best = std::min(best, ti);
              break;
            }
          }
        }
      }
      if (std::abs(d.z()) > 1e-12f) {
        for (float zc : {c.z(), c.z() + h}) {
          float ti = (zc - o.z()) / d.z();
          if (ti <= tmin || ti >= best) continue;
          float x = ox + ti * d.x(), y = oy + ti * d.y();
          if (x * x + y * y <= r * r) best = ti;
        }
      }
      if (best == INFINITY) return false;
      t = best;
      return true;
    }
    case Shape::box: {
      // Into the box frame: rotate by −yaw about the centre.
      V3 rel = o - c;
      V3 lo3(cos_yaw * rel.x() + sin_yaw * rel.y(), -sin_yaw * rel.x() + cos_yaw * rel.y(), rel.z());
      V3 ld(cos_yaw * d.x() + sin_yaw * d.y(), -sin_yaw * d.x() + cos_yaw * d.y(), d.z());
      float t0 = -INFINITY, t1 = INFINITY;
      for (int i = 0; i < 3; ++i) {
        if (std::abs(ld[i]) < 1e-12f) {
          if (std::abs(lo3[i]) > half[i]) return false;
          continue;
        }
        float inv = 1.0f / ld[i];
        float a = (-half[i] - lo3[i]) * inv, b = (half[i] - lo3[i]) * inv;
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
        if (t0 > t1) return false;
      }
      if (t0 > tmin) return t = t0, true;
      if (t1 > tmin) return t = t1, true;
      return false;
    }
  }
  return false;
}

V3 Primitive::normal_at(const V3& p) const {
  switch (shape) {
    case Shape::sphere: return (p - c).normalized();
    case Shape::cylinder: {
      if (p.z() >= c.z() + h - 1e-4f) return V3::UnitZ();
      if (p.z() <= c.z() + 1e-4f) return -V3::UnitZ();
      return V3(p.x() - c.x(), p.y() - c.y(), 0).normalized();
    }
    case Shape::box: {
      V3 rel = p - c;
      V3 l(cos_yaw * rel.x() + sin_yaw * rel.y(), -sin_yaw * rel.x() + cos_yaw * rel.y(), rel.z());
      int axis = 0;
      float best = -INFINITY;
      for (int i = 0; i < 3; ++i) {
        float q = std::abs(l[i]) / half[i];
        if (q > best) best = q, axis = i;
      }
      V3 n = V3::Zero();
      n[axis] = l[axis] > 0 ? 1.f : -1.f;
      return V3(cos_yaw * n.x() - sin_yaw * n.y(), sin_yaw * n.x() + cos_yaw * n.y(), n.z());
    }
  }
  return V3::UnitZ();
}

const Color& Scene::floor_color(float x, float y) const {
  // Later rooms lie on earlier ones (a stock area in a hall), as on the map.
  for (auto r = rooms.rbegin(); r != rooms.rend(); ++r)
    if (x >= r->min.x() && x <= r->max.x() && y >= r->min.y() && y <= r->max.y()) return r->floor;
  return floor;
}

float Scene::light_at(const V3& p, const V3& n) const {
  float e = ambient;
  for (const auto& l : lights) {
    V3 L = l.pos - p;
    float d2 = L.squaredNorm();
    float d = std::sqrt(d2);
    float lambert = std::max(0.f, n.dot(L) / d);
    if (l.kind == Light::Kind::window) lambert *= std::max(0.f, -l.normal.dot(L) / d);
    e += l.intensity * lambert / (1 + d2 / (l.range * l.range));
  }
  return e;
}

Primitive make_sphere(const Vec3& centre, double r, const Color& c) {
  Primitive p;
  p.shape = Primitive::Shape::sphere;
  p.c = centre.cast<float>();
  p.r = static_cast<float>(r);
  p.color = p.color2 = c;
  p.finish();
  return p;
}

Primitive make_cylinder(const Vec3& bottom, double r, double h, const Color& c) {
  Primitive p;
  p.shape = Primitive::Shape::cylinder;
  p.c = bottom.cast<float>();
  p.r = static_cast<float>(r);
  p.h = static_cast<float>(h);
  p.color = p.color2 = c;
  p.finish();
  return p;
}

Primitive make_box(const Vec3& centre, const Vec3& size, double yaw, const Color& c) {
  Primitive p;
  p.shape = Primitive::Shape::box;
  p.c = centre.cast<float>();
  p.half = (size / 2).cast<float>();
  p.cos_yaw = static_cast<float>(std::cos(yaw));
  p.sin_yaw = static_cast<float>(std::sin(yaw));
  p.color = p.color2 = c;
  p.finish();
  return p;
}

void add_object(const Object& o, std::vector<Primitive>& out) {
  const Vec3& s = o.size;
  Vec3 base(o.pos.x(), o.pos.y(), o.z);
  size_t first = out.size();
  if (o.type == "ball") {
    out.push_back(make_sphere(base + Vec3(0, 0, s.x() / 2), s.x() / 2, o.color));
  } else if (o.type == "cylinder") {
    out.push_back(make_cylinder(base, s.x() / 2, s.z(), o.color));
  } else if (o.type == "trashcan") {
    Primitive p = make_cylinder(base, s.x() / 2, s.z(), o.color);
    p.color2 = o.color * 0.45;  // darker rim
    p.split_z = static_cast<float>(o.z + s.z() * 0.9);
    out.push_back(p);
  } else if (o.type == "bottle") {
    out.push_back(make_cylinder(base, s.x() / 2, s.z() * 0.7, o.color));
    out.push_back(make_cylinder(base + Vec3(0, 0, s.z() * 0.7), s.x() * 0.18, s.z() * 0.3, o.color));
  } else if (o.type == "block" || o.type == "palette") {
    out.push_back(make_box(base + Vec3(0, 0, s.z() / 2), s, o.yaw, o.color));
  } else if (o.type == "table") {
    const double top = 0.04, leg = 0.05;
    out.push_back(make_box(base + Vec3(0, 0, s.z() - top / 2), Vec3(s.x(), s.y(), top), o.yaw, o.color));
    double c = std::cos(o.yaw), sn = std::sin(o.yaw);
    for (int i = 0; i < 4; ++i) {
      double lx = (i & 1 ? 1 : -1) * (s.x() / 2 - leg), ly = (i & 2 ? 1 : -1) * (s.y() / 2 - leg);
      Vec3 at = base + Vec3(c * lx - sn * ly, sn * lx + c * ly, (s.z() - top) / 2);
      out.push_back(make_box(at, Vec3(leg, leg, s.z() - top), o.yaw, o.color * 0.7));
    }
  }
  for (size_t i = first; i < out.size(); ++i) out[i].emissive = o.emissive;
}

void add_person(const Person& p, const Vec2& at, double heading, std::vector<Primitive>& out) {
  const double H = p.height;
  double c = std::cos(heading), s = std::sin(heading);
  double leg_h = 0.47 * H, torso_top = 0.82 * H, head_r = 0.06 * H;
  for (int side : {-1, 1}) {
    Vec3 foot(at.x() - s * 0.1 * side, at.y() + c * 0.1 * side, 0);
    out.push_back(make_cylinder(foot, 0.075, leg_h, p.trousers));
  }
  Primitive torso = make_box(Vec3(at.x(), at.y(), (leg_h + torso_top) / 2), Vec3(0.24, 0.42, torso_top - leg_h),
                             heading, p.shirt.front());
  if (p.shirt.size() > 1) {
    torso.color = p.shirt[1];  // lower half
    torso.color2 = p.shirt[0];
    torso.split_z = static_cast<float>((leg_h + torso_top) / 2);
  }
  out.push_back(torso);
  out.push_back(make_cylinder(Vec3(at.x(), at.y(), torso_top), 0.05, H - 2 * head_r - torso_top + 0.01, p.skin));
  out.push_back(make_sphere(Vec3(at.x(), at.y(), H - head_r), head_r, p.skin));
}

void add_wall(const Wall& w, std::vector<Primitive>& out) {
  Vec2 d = w.b - w.a;
  Vec2 m = (w.a + w.b) / 2;
  out.push_back(make_box(Vec3(m.x(), m.y(), w.height / 2), Vec3(d.norm() + w.thickness, w.thickness, w.height),
                         std::atan2(d.y(), d.x()), w.color));
}

}  // namespace fovea::sim
