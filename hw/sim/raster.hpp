#pragma once
// The renderer's geometry for one frame, in the camera's terms, and the depth kernels that test a
// span of one pixel row against one surface, four pixels at a time.
//
// A pixel's ray is d = R (x, y, 1) for its undistorted normalised coordinates (x, y), so any world
// quantity w·d is linear in (x, y): three numbers per frame (`Lin`) instead of a rotation per
// pixel, and the ray parameter t is the camera-frame depth z. Each primitive becomes the surfaces
// the camera can see: a box its faces turned towards the camera (all six, turned inwards, when
// the camera is inside), a cylinder its side and the cap facing the camera, a sphere itself; each
// surface with the pixel rectangle its bounds project to (clipped to the near plane, mapped
// through the distortion), outside which no pixel is tested.
//
// Header-only and included by renderer.cpp alone: CMakeLists.txt compiles renderer.cpp at -O2 in
// every build type, and these loops are the ones that must be optimised in a Debug or ASan build.

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/hal/intrin.hpp>

#include "hw/sim/renderer.hpp"
#include "hw/sim/scene.hpp"

namespace fovea::sim::raster {

using V3 = Eigen::Vector3f;
using cv::v_float32x4;
using cv::v_int32x4;

constexpr int kFloor = -1, kCeiling = -2, kSky = -3;  // ids of what is not a surface
constexpr float kNear = 1e-3f;                        // depth (m) below which nothing is drawn

inline v_float32x4 splat(float v) { return cv::v_setall_f32(v); }

// w·d as a function of the pixel's (x, y).
struct Lin {
  float a = 0, b = 0, c = 0;
  Lin() = default;
  Lin(const V3& w, const Eigen::Matrix3f& R) {
    V3 r = R.transpose() * w;
    a = r.x(), b = r.y(), c = r.z();
  }
  float at(float x, float y) const { return a * x + b * y + c; }
  v_float32x4 at(const v_float32x4& x, const v_float32x4& y) const {
    return cv::v_fma(splat(a), x, cv::v_fma(splat(b), y, splat(c)));
  }
};

// The same with its coefficients in registers, for the four-pixel loops (a Lin read through a
// reference would be reloaded after every store to a row buffer).
struct Lin4 {
  v_float32x4 a, b, c;
  explicit Lin4(const Lin& l) : a(splat(l.a)), b(splat(l.b)), c(splat(l.c)) {}
  v_float32x4 at(const v_float32x4& x, const v_float32x4& y) const { return cv::v_fma(a, x, cv::v_fma(b, y, c)); }
};

struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) × [y0, y1)
  bool empty() const { return x0 >= x1 || y0 >= y1; }
};

// What a pixel's ray can hit. Ray o + t·d; o is the camera centre, every constant below is taken
// relative to it.
struct Surface {
  enum class Kind { face, side, cap, ball };
  Kind kind = Kind::face;
  int prim = 0;  // index into Scene::prims
  PixelRect rect;
  // face: plane n·p = n·q at distance h = n·(o − q) > 0 from the camera (n towards the camera);
  //       in-plane coordinates u = u0 + t·(e1·d), v = v0 + t·(e2·d) within ±hu, ±hv.
  Lin nd, ud, vd;
  float h = 0, u0 = 0, v0 = 0, hu = 0, hv = 0;
  V3 normal = V3::UnitZ();
  // side, cap, ball: (ox, oy, oz) = o − centre (a cylinder's bottom centre); dx, dy, dz = d's axes.
  Lin dx, dy, dz, bd;  // ball: bd = (o − c)·d
  float ox = 0, oy = 0, oz = 0;
  float cc = 0;          // side: ox² + oy² − r²; ball: |o − c|² − r²; cap: r²
  float z0 = 0, z1 = 0;  // side: height range relative to o; cap: z0 = cap height − o.z
};

// Pixel bounds of a convex solid given by its corners: the corners in front of the near plane and
// the near-plane crossings of every pair of them (a superset of its edges), projected, clipped to
// the image's normalised bounds and mapped through the distortion along the rectangle's boundary.
inline PixelRect pixel_rect(const V3* world, int n, const Eigen::Matrix3f& Rt, const V3& o, const CameraModel& cam) {
  V3 c[8];
  for (int i = 0; i < n; ++i) c[i] = Rt * (world[i] - o);
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  auto add = [&](const V3& p) {
    double x = p.x() / p.z(), y = p.y() / p.z();
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  };
  for (int i = 0; i < n; ++i)
    if (c[i].z() >= kNear) add(c[i]);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((c[i].z() < kNear) != (c[j].z() < kNear))
        add(c[i] + (c[j] - c[i]) * ((kNear - c[i].z()) / (c[j].z() - c[i].z())));
  if (!(x0 <= x1)) return {};
  const auto &lo = cam.ideal_lo(), &hi = cam.ideal_hi();
  x0 = std::max(x0, lo.x()), y0 = std::max(y0, lo.y()), x1 = std::min(x1, hi.x()), y1 = std::min(y1, hi.y());
  if (x0 > x1 || y0 > y1) return {};
  double u0 = INFINITY, v0 = INFINITY, u1 = -INFINITY, v1 = -INFINITY;
  const int steps = cam.intrinsics().dist.empty() ? 1 : 8;
  for (int k = 0; k <= steps; ++k) {
    double f = static_cast<double>(k) / steps;
    for (auto [x, y] : {std::pair{x0 + f * (x1 - x0), y0}, std::pair{x0 + f * (x1 - x0), y1},
                        std::pair{x0, y0 + f * (y1 - y0)}, std::pair{x1, y0 + f * (y1 - y0)}}) {
      Eigen::Vector2d px = cam.to_pixel(x, y);
      u0 = std::min(u0, px.x()), u1 = std::max(u1, px.x()), v0 = std::min(v0, px.y()), v1 = std::max(v1, px.y());
    }
  }
  PixelRect r;
  r.x0 = std::max(0, static_cast<int>(std::floor(u0)) - 1);
  r.y0 = std::max(0, static_cast<int>(std::floor(v0)) - 1);
  r.x1 = std::min(cam.width(), static_cast<int>(std::ceil(u1)) + 2);
  r.y1 = std::min(cam.height(), static_cast<int>(std::ceil(v1)) + 2);
  return r;
}

// The camera's view of a scene: its surfaces, culled to those that project into the image.
class View {
 public:
  View(const Eigen::Matrix3f& R, const V3& o, const CameraModel& cam)
      : R_(R), Rt_(R.transpose()), o_(o), cam_(cam), dx_(V3::UnitX(), R), dy_(V3::UnitY(), R), dz_(V3::UnitZ(), R) {}

  void build(const Scene& scene, std::vector<Surface>& out) const {
    out.clear();
    for (size_t k = 0; k < scene.prims.size(); ++k) {
      const Primitive& p = scene.prims[k];
      V3 corners[8];
      for (int i = 0; i < 8; ++i)
        corners[i] = V3((i & 1) ? p.hi.x() : p.lo.x(), (i & 2) ? p.hi.y() : p.lo.y(), (i & 4) ? p.hi.z() : p.lo.z());
      PixelRect whole = pixel_rect(corners, 8, Rt_, o_, cam_);
      if (whole.empty()) continue;  // behind the camera or outside the field of view
      const int id = static_cast<int>(k);
      switch (p.shape) {
        case Primitive::Shape::box: add_box(p, id, out); break;
        case Primitive::Shape::cylinder: add_cylinder(p, id, whole, out); break;
        case Primitive::Shape::sphere: add_ball(p, id, whole, out); break;
      }
    }
  }

  const Lin& dx() const { return dx_; }
  const Lin& dy() const { return dy_; }
  const Lin& dz() const { return dz_; }

 private:
  void add_box(const Primitive& p, int id, std::vector<Surface>& out) const {
    const V3 axes[3] = {V3(p.cos_yaw, p.sin_yaw, 0), V3(-p.sin_yaw, p.cos_yaw, 0), V3::UnitZ()};
    const V3 rel = o_ - p.c;
    bool inside = true;
    for (int a = 0; a < 3; ++a) inside = inside && std::abs(axes[a].dot(rel)) < p.half[a];
    for (int a = 0; a < 3; ++a)
      for (float sign : {-1.f, 1.f}) {
        V3 n = sign * axes[a];
        V3 q = p.c + n * p.half[a];
        float h = n.dot(o_ - q);
        if (inside) n = -n, h = -h;  // seen from inside: the faces turned inwards
        else if (h <= 0) continue;   // turned away from the camera
        const int a1 = (a + 1) % 3, a2 = (a + 2) % 3;
        const V3 &e1 = axes[a1], &e2 = axes[a2];
        V3 corners[4];
        for (int i = 0; i < 4; ++i)
          corners[i] = q + e1 * ((i & 1) ? p.half[a1] : -p.half[a1]) + e2 * ((i & 2) ? p.half[a2] : -p.half[a2]);
        Surface s;
        s.rect = pixel_rect(corners, 4, Rt_, o_, cam_);
        if (s.rect.empty()) continue;
        s.kind = Surface::Kind::face;
        s.prim = id;
        s.nd = Lin(n, R_);
        s.ud = Lin(e1, R_);
        s.vd = Lin(e2, R_);
        s.h = h;
        s.u0 = e1.dot(o_ - q);
        s.v0 = e2.dot(o_ - q);
        s.hu = p.half[a1];
        s.hv = p.half[a2];
        s.normal = n;
        out.push_back(s);
      }
  }

  Surface centred(Surface::Kind kind, const Primitive& p, int id, const PixelRect& rect) const {
    Surface s;
    s.kind = kind;
    s.prim = id;
    s.rect = rect;
    s.dx = dx_, s.dy = dy_, s.dz = dz_;
    s.ox = o_.x() - p.c.x(), s.oy = o_.y() - p.c.y(), s.oz = o_.z() - p.c.z();
    return s;
  }

  void add_cylinder(const Primitive& p, int id, const PixelRect& whole, std::vector<Surface>& out) const {
    Surface side = centred(Surface::Kind::side, p, id, whole);
    side.cc = side.ox * side.ox + side.oy * side.oy - p.r * p.r;
    side.z0 = p.c.z() - o_.z();
    side.z1 = p.c.z() + p.h - o_.z();
    out.push_back(side);
    // A cap is seen from its outer side, or from inside the cylinder.
    const bool inside = side.cc < 0 && side.z0 < 0 && side.z1 > 0;
    for (float zc : {p.c.z(), p.c.z() + p.h}) {
      const bool top = zc > p.c.z();
      if (!inside && (top ? o_.z() <= zc : o_.z() >= zc)) continue;
      V3 corners[4];
      for (int i = 0; i < 4; ++i) corners[i] = V3((i & 1) ? p.hi.x() : p.lo.x(), (i & 2) ? p.hi.y() : p.lo.y(), zc);
      PixelRect rect = pixel_rect(corners, 4, Rt_, o_, cam_);
      if (rect.empty()) continue;
      Surface cap = centred(Surface::Kind::cap, p, id, rect);
      cap.cc = p.r * p.r;
      cap.z0 = zc - o_.z();
      out.push_back(cap);
    }
  }

  void add_ball(const Primitive& p, int id, const PixelRect& whole, std::vector<Surface>& out) const {
    Surface s = centred(Surface::Kind::ball, p, id, whole);
    s.bd = Lin(o_ - p.c, R_);
    s.cc = (o_ - p.c).squaredNorm() - p.r * p.r;
    out.push_back(s);
  }

  Eigen::Matrix3f R_, Rt_;
  V3 o_;
  const CameraModel& cam_;
  Lin dx_, dy_, dz_;
};

// ---- depth kernels: over row pixels [x0, x1) (multiples of 4; the row buffers are padded to a
// multiple of 4), where the surface is hit nearer than `depth`, depth and id take the hit.

// The floor or the ceiling, whichever the ray meets (nothing when it is level or the camera is
// outside them): the depth every row starts from.
inline void planes_row(const Lin& lin_dz, float oz, float ceiling, const float* xs, const float* ys, float* depth,
                       int* id, int n) {
  const Lin4 dz(lin_dz);
  const v_float32x4 near = splat(kNear), inf = splat(INFINITY), down = splat(-1e-9f), up = splat(1e-9f);
  const v_float32x4 to_floor = splat(-oz), to_ceiling = splat(ceiling - oz);
  const v_int32x4 floor_id = cv::v_setall_s32(kFloor), ceiling_id = cv::v_setall_s32(kCeiling),
                  sky_id = cv::v_setall_s32(kSky);
  for (int x = 0; x < n; x += 4) {
    v_float32x4 d = dz.at(cv::v_load(xs + x), cv::v_load(ys + x));
    v_float32x4 is_floor = d<down, is_ceiling = d> up;
    v_float32x4 t = cv::v_select(is_floor | is_ceiling, cv::v_select(is_floor, to_floor, to_ceiling) / d, inf);
    v_int32x4 i = cv::v_select(cv::v_reinterpret_as_s32(is_floor), floor_id,
                               cv::v_select(cv::v_reinterpret_as_s32(is_ceiling), ceiling_id, sky_id));
    v_float32x4 hidden = t < near;  // camera under the floor or above the ceiling
    cv::v_store(depth + x, cv::v_select(hidden, inf, t));
    cv::v_store(id + x, cv::v_select(cv::v_reinterpret_as_s32(hidden), sky_id, i));
  }
}

// `hit(x, y, t)` returns the lanes whose ray meets the surface beyond the near plane, t the depth.
template <class Hit>
void span(const float* xs, const float* ys, float* depth, int* id, int x0, int x1, int surface, Hit hit) {
  const v_int32x4 sid = cv::v_setall_s32(surface);
  for (int x = x0; x < x1; x += 4) {
    v_float32x4 d = cv::v_load(depth + x), t;
    v_float32x4 m = hit(cv::v_load(xs + x), cv::v_load(ys + x), t);  // sets t: before the comparison
    m = m & (t < d);
    cv::v_store(depth + x, cv::v_select(m, t, d));
    cv::v_store(id + x, cv::v_select(cv::v_reinterpret_as_s32(m), sid, cv::v_load(id + x)));
  }
}

inline void surface_row(const Surface& s, int surface, const float* xs, const float* ys, float* depth, int* id, int x0,
                        int x1) {
  const v_float32x4 zero = splat(0), near = splat(kNear);
  switch (s.kind) {
    case Surface::Kind::face: {
      const v_float32x4 h = splat(s.h), u0 = splat(s.u0), v0 = splat(s.v0), hu = splat(s.hu), hv = splat(s.hv);
      const Lin4 n_d(s.nd), u_d(s.ud), v_d(s.vd);
      span(xs, ys, depth, id, x0, x1, surface, [&](const v_float32x4& x, const v_float32x4& y, v_float32x4& t) {
        v_float32x4 nd = n_d.at(x, y);
        t = h / (zero - nd);
        v_float32x4 u = cv::v_fma(t, u_d.at(x, y), u0), v = cv::v_fma(t, v_d.at(x, y), v0);
        return (nd < zero) & (t > near) & (cv::v_abs(u) <= hu) & (cv::v_abs(v) <= hv);
      });
      break;
    }
    case Surface::Kind::side: {
      // |(o − c)xy + t·dxy|² = r²: a t² + 2 b t + cc = 0, the first root within the height range.
      const v_float32x4 ox = splat(s.ox), oy = splat(s.oy), cc = splat(s.cc), z0 = splat(s.z0), z1 = splat(s.z1),
                        tiny = splat(1e-12f);
      const Lin4 lx(s.dx), ly(s.dy), lz(s.dz);
      span(xs, ys, depth, id, x0, x1, surface, [&](const v_float32x4& x, const v_float32x4& y, v_float32x4& t) {
        v_float32x4 dx = lx.at(x, y), dy = ly.at(x, y), dz = lz.at(x, y);
        v_float32x4 a = cv::v_fma(dx, dx, dy * dy), b = cv::v_fma(ox, dx, oy * dy);
        v_float32x4 disc = cv::v_fma(b, b, zero - a * cc);
        v_float32x4 root = cv::v_sqrt(cv::v_max(disc, zero));
        v_float32x4 t0 = (zero - b - root) / a, t1 = (root - b) / a;
        v_float32x4 zt0 = t0 * dz, zt1 = t1 * dz;
        v_float32x4 ok0 = (t0 > near) & (zt0 >= z0) & (zt0 <= z1), ok1 = (t1 > near) & (zt1 >= z0) & (zt1 <= z1);
        t = cv::v_select(ok0, t0, t1);
        return (a > tiny) & (disc >= zero) & (ok0 | ok1);
      });
      break;
    }
    case Surface::Kind::cap: {
      const v_float32x4 ox = splat(s.ox), oy = splat(s.oy), r2 = splat(s.cc), zc = splat(s.z0);
      const Lin4 lx(s.dx), ly(s.dy), lz(s.dz);
      span(xs, ys, depth, id, x0, x1, surface, [&](const v_float32x4& x, const v_float32x4& y, v_float32x4& t) {
        t = zc / lz.at(x, y);
        v_float32x4 px = cv::v_fma(t, lx.at(x, y), ox), py = cv::v_fma(t, ly.at(x, y), oy);
        return (t > near) & (cv::v_fma(px, px, py * py) <= r2);
      });
      break;
    }
    case Surface::Kind::ball: {
      // |o − c + t·d|² = r² with |d|² = x² + y² + 1 (R is a rotation).
      const v_float32x4 one = splat(1), cc = splat(s.cc);
      const Lin4 bd(s.bd);
      span(xs, ys, depth, id, x0, x1, surface, [&](const v_float32x4& x, const v_float32x4& y, v_float32x4& t) {
        v_float32x4 a = cv::v_fma(x, x, cv::v_fma(y, y, one)), b = bd.at(x, y);
        v_float32x4 disc = cv::v_fma(b, b, zero - a * cc);
        v_float32x4 root = cv::v_sqrt(cv::v_max(disc, zero));
        v_float32x4 t0 = (zero - b - root) / a, t1 = (root - b) / a;
        v_float32x4 ok0 = t0 > near;
        t = cv::v_select(ok0, t0, t1);
        return (disc >= zero) & (ok0 | (t1 > near));
      });
      break;
    }
  }
}

// A band of image rows: their rays, and the depth and id of what each pixel shows; row r of the
// image at (r − r0) · stride.
struct Band {
  int r0 = 0, r1 = 0, stride = 0;
  std::vector<float> xs, ys, depth;
  std::vector<int> id;
  Band(int rows, int row_stride)
      : stride(row_stride), xs(static_cast<size_t>(rows * row_stride)), ys(xs.size()), depth(xs.size()), id(xs.size()) {
  }
  size_t at(int c, int r) const { return static_cast<size_t>((r - r0) * stride + c); }
};

// Rows [r0, r1) into the band: their rays, the floor or ceiling, then every surface whose
// rectangle reaches the row. `here` is scratch.
inline void trace_band(const View& view, const std::vector<Surface>& surfaces, const CameraModel& cam, float oz,
                       float ceiling, int r0, int r1, Band& band, std::vector<int>& here) {
  band.r0 = r0, band.r1 = r1;
  here.clear();
  for (size_t k = 0; k < surfaces.size(); ++k)
    if (surfaces[k].rect.y0 < r1 && surfaces[k].rect.y1 > r0) here.push_back(static_cast<int>(k));
  const int stride = band.stride;
  for (int row = r0; row < r1; ++row) {
    const size_t at = band.at(0, row);
    float *xs = band.xs.data() + at, *ys = band.ys.data() + at, *depth = band.depth.data() + at;
    int* id = band.id.data() + at;
    cam.row_rays(row, xs, ys);
    planes_row(view.dz(), oz, ceiling, xs, ys, depth, id, stride);
    for (int k : here) {
      const Surface& s = surfaces[static_cast<size_t>(k)];
      if (row < s.rect.y0 || row >= s.rect.y1) continue;
      surface_row(s, k, xs, ys, depth, id, s.rect.x0 / 4 * 4, std::min(stride, (s.rect.x1 + 3) / 4 * 4));
    }
  }
}

}  // namespace fovea::sim::raster
