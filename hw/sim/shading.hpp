#pragma once
// The renderer's shading, after raster.hpp has found what every pixel of a band of rows shows.
//
// Lambertian irradiance (ambient, lamps, windows; no shadows) is smooth across one surface, so it
// is evaluated at the four corner pixels of an 8×8 block that shows one surface and interpolated
// inside it, if the block's extent on the surface is small beside its distance to the nearest
// light and the surface's curvature (kSmooth); otherwise the block splits into 4×4 blocks, and
// the pixels of a 4×4 block that still fails are lit exactly, four at a time. Albedo (room floors,
// tiles, two-colour surfaces) is per pixel. Colours go to a float row buffer, then to bytes with
// the sensor noise in one pass.
//
// Header-only and included by renderer.cpp alone, for the same reason as raster.hpp.

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "hw/sim/raster.hpp"

namespace fovea::sim::shading {

using cv::v_float32x4;
using raster::kCeiling;
using raster::kFloor;
using raster::kSky;
using raster::splat;
using raster::Surface;
using raster::V3;

constexpr int kBlock = 8, kMinBlock = 4;  // shading blocks (pixels); a block that fails splits in four
// Irradiance is interpolated across a block only where the block's extent on its surface is at most
// this fraction of its distance to the nearest light and of the surface's radius of curvature: the
// error of a linear fit then stays below about kSmooth²/8 of the light's value, under a grey level.
constexpr float kSmooth = 0.15f;

using Rgb = std::array<float, 3>;  // B, G, R in [0, 1]

inline Rgb rgb(const Color& c) {
  return {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
}

// Colours and lights of one frame in float, and how a point of a surface is lit.
class Shader {
 public:
  Shader(const Scene& scene, const std::vector<Surface>& surfaces, const raster::View& view, const V3& o)
      : scene_(scene), surfaces_(surfaces), view_(view), o_(o), dx_(view.dx()), dy_(view.dy()), dz_(view.dz()),
        floor_(rgb(scene.floor)), ceiling_(rgb(scene.ceiling)) {
    for (const auto& r : scene.rooms) {
      const Rgb c = rgb(r.floor);
      rooms_.push_back({c,
                        splat(static_cast<float>(r.min.x())),
                        splat(static_cast<float>(r.min.y())),
                        splat(static_cast<float>(r.max.x())),
                        splat(static_cast<float>(r.max.y())),
                        {splat(c[0]), splat(c[1]), splat(c[2])}});
    }
    for (const auto& l : scene.lights)
      lights_.push_back({splat(l.pos.x()), splat(l.pos.y()), splat(l.pos.z()), splat(l.normal.x()), splat(l.normal.y()),
                         splat(l.intensity), splat(1 / (l.range * l.range)), l.kind == Light::Kind::window});
    for (const auto& p : scene.prims) materials_.push_back({rgb(p.color), rgb(p.color2), p.split_z, p.emissive});
  }

  V3 direction(float x, float y) const { return {view_.dx().at(x, y), view_.dy().at(x, y), view_.dz().at(x, y)}; }
  void directions4(const v_float32x4& x, const v_float32x4& y, v_float32x4 d[3]) const {
    d[0] = dx_.at(x, y), d[1] = dy_.at(x, y), d[2] = dz_.at(x, y);
  }
  // Points at depths t along rays d, four at a time.
  void points4(const v_float32x4 d[3], const v_float32x4& t, v_float32x4 p[3]) const {
    for (int a = 0; a < 3; ++a) p[a] = cv::v_fma(t, d[a], splat(o_[a]));
  }

  // Whether pixels showing `id` are lit; the others are the sky (black) or emissive.
  bool lit(int id) const { return id == kFloor || id == kCeiling || (id >= 0 && !material(id).emissive); }

  // Radius of curvature of what `id` shows (∞ for planes).
  float radius(int id) const {
    if (id < 0) return INFINITY;
    const Surface& s = surfaces_[static_cast<size_t>(id)];
    const bool curved = s.kind == Surface::Kind::side || s.kind == Surface::Kind::ball;
    return curved ? scene_.prims[static_cast<size_t>(s.prim)].r : INFINITY;
  }

  // Surface normal at p, turned towards the camera (d: the ray).
  V3 normal(int id, const V3& p, const V3& d) const {
    if (id == kFloor) return V3::UnitZ();
    if (id == kCeiling) return -V3::UnitZ();
    const Surface& s = surfaces_[static_cast<size_t>(id)];
    const Primitive& pr = scene_.prims[static_cast<size_t>(s.prim)];
    V3 n;
    switch (s.kind) {
      case Surface::Kind::face: return s.normal;
      case Surface::Kind::cap: return V3(0, 0, d.z() > 0 ? -1.f : 1.f);
      case Surface::Kind::side: n = V3(p.x() - pr.c.x(), p.y() - pr.c.y(), 0).normalized(); break;
      case Surface::Kind::ball: n = (p - pr.c).normalized(); break;
    }
    return n.dot(d) > 0 ? -n : n;
  }

  // normal() of four points p that all show `id`, rays d (x, y, z vectors).
  void normals4(int id, const v_float32x4 p[3], const v_float32x4 d[3], v_float32x4 n[3]) const {
    const v_float32x4 zero = splat(0), one = splat(1);
    if (id == kFloor || id == kCeiling) {
      n[0] = n[1] = zero, n[2] = splat(id == kFloor ? 1.f : -1.f);
      return;
    }
    const Surface& s = surfaces_[static_cast<size_t>(id)];
    const Primitive& pr = scene_.prims[static_cast<size_t>(s.prim)];
    switch (s.kind) {
      case Surface::Kind::face:
        for (int a = 0; a < 3; ++a) n[a] = splat(s.normal[a]);
        return;
      case Surface::Kind::cap: n[0] = n[1] = zero, n[2] = cv::v_select(d[2] > zero, splat(-1), one); return;
      case Surface::Kind::side: n[0] = p[0] - splat(pr.c.x()), n[1] = p[1] - splat(pr.c.y()), n[2] = zero; break;
      case Surface::Kind::ball:
        for (int a = 0; a < 3; ++a) n[a] = p[a] - splat(pr.c[a]);
        break;
    }
    const v_float32x4 norm2 = cv::v_fma(n[0], n[0], cv::v_fma(n[1], n[1], n[2] * n[2]));
    const v_float32x4 towards = cv::v_fma(n[0], d[0], cv::v_fma(n[1], d[1], n[2] * d[2])) > zero;
    const v_float32x4 k = cv::v_select(towards, splat(-1), one) / cv::v_sqrt(norm2);
    for (int a = 0; a < 3; ++a) n[a] = n[a] * k;
  }

  // Irradiance factor at four points p with normals n (x, y, z vectors); the squared distance to
  // the nearest light goes to `nearest2`. Lamps: intensity · cos / (1 + d²/range²); windows the
  // same times the cosine off the window's normal.
  v_float32x4 irradiance4(const v_float32x4 p[3], const v_float32x4 n[3], v_float32x4& nearest2) const {
    const v_float32x4 zero = splat(0), one = splat(1);
    v_float32x4 e = splat(scene_.ambient);
    nearest2 = splat(INFINITY);
    for (const auto& l : lights_) {
      const v_float32x4 lx = l.x - p[0], ly = l.y - p[1], lz = l.z - p[2];
      const v_float32x4 d2 = cv::v_fma(lx, lx, cv::v_fma(ly, ly, lz * lz));
      nearest2 = cv::v_min(nearest2, d2);
      const v_float32x4 inv = one / cv::v_sqrt(d2);
      v_float32x4 lambert = cv::v_max(zero, cv::v_fma(n[0], lx, cv::v_fma(n[1], ly, n[2] * lz)) * inv);
      if (l.window) lambert = lambert * cv::v_max(zero, (zero - cv::v_fma(l.nx, lx, l.ny * ly)) * inv);
      e = cv::v_fma(l.intensity * lambert, one / cv::v_fma(d2, l.inv_range2, one), e);
    }
    return e;
  }

  // Surface colour at p before lighting (an emissive surface: its light).
  Rgb albedo(int id, const V3& p) const {
    if (id == kCeiling) return ceiling_;
    if (id == kFloor) {
      Rgb c = floor_;
      // Later rooms lie on earlier ones (a stock area in a hall), as on the map.
      for (auto r = rooms_.rbegin(); r != rooms_.rend(); ++r)
        if (p.x() >= r->x0.get0() && p.x() <= r->x1.get0() && p.y() >= r->y0.get0() && p.y() <= r->y1.get0()) {
          c = r->floor;
          break;
        }
      // 0.5 m tiles; in float, as the far floor lies beyond an int's range (there every tile is even).
      const float tiles = std::floor(p.x() * 2) + std::floor(p.y() * 2);
      if (std::fmod(std::abs(tiles), 2.f) == 1.f) c = {c[0] * 0.9f, c[1] * 0.9f, c[2] * 0.9f};
      return c;
    }
    const Material& m = material(id);
    return p.z() > m.split_z ? m.color2 : m.color;
  }

  // Colours (albedo × light) of pixels [c0, c1) of one row, which all show `id`, four at a time
  // (c0 a multiple of 4): rays xs, ys, depths t and light factors e in, B, G, R per pixel out.
  void colour_run(int id, int c0, int c1, const float* xs, const float* ys, const float* t, const float* e,
                  float* out) const {
    if (id == kSky) return std::fill(out + 3 * c0, out + 3 * c1, 0.f);
    auto put = [&](int c, const v_float32x4& b, const v_float32x4& g, const v_float32x4& r) {
      const v_float32x4 light = cv::v_load(e + c);
      cv::v_store_interleave(out + 3 * c, b * light, g * light, r * light);
    };
    auto xy = [&](int c) { return std::pair{cv::v_load(xs + c), cv::v_load(ys + c)}; };
    if (id == kFloor) {
      const v_float32x4 ox = splat(o_.x()), oy = splat(o_.y()), two = splat(2), dark = splat(0.9f), one = splat(1),
                        big = splat(16777216.f), low = splat(-16777216.f);
      const cv::v_int32x4 odd_bit = cv::v_setall_s32(1);
      for (int c = c0; c < c1; c += 4) {
        const auto [x, y] = xy(c);
        const v_float32x4 depth = cv::v_load(t + c);
        const v_float32x4 px = cv::v_fma(depth, dx_.at(x, y), ox), py = cv::v_fma(depth, dy_.at(x, y), oy);
        v_float32x4 b = splat(floor_[0]), g = splat(floor_[1]), r = splat(floor_[2]);
        for (const auto& room : rooms_) {  // later rooms over earlier ones
          const v_float32x4 in = (px >= room.x0) & (px <= room.x1) & (py >= room.y0) & (py <= room.y1);
          b = cv::v_select(in, room.colour[0], b), g = cv::v_select(in, room.colour[1], g);
          r = cv::v_select(in, room.colour[2], r);
        }
        // 0.5 m tiles; past 2²⁴ every float is an even integer, as in albedo().
        const cv::v_int32x4 odd = (cv::v_floor(cv::v_min(cv::v_max(px * two, low), big)) +
                                   cv::v_floor(cv::v_min(cv::v_max(py * two, low), big))) &
                                  odd_bit;
        const v_float32x4 tile = cv::v_select(cv::v_reinterpret_as_f32(odd == odd_bit), dark, one);
        put(c, b * tile, g * tile, r * tile);
      }
      return;
    }
    const Rgb &lower = id == kCeiling ? ceiling_ : material(id).color,
              &upper = id == kCeiling ? ceiling_ : material(id).color2;
    const v_float32x4 b0 = splat(lower[0]), g0 = splat(lower[1]), r0 = splat(lower[2]);
    if (id == kCeiling || material(id).split_z >= 1e8f) {
      for (int c = c0; c < c1; c += 4) put(c, b0, g0, r0);
      return;
    }
    const v_float32x4 b1 = splat(upper[0]), g1 = splat(upper[1]), r1 = splat(upper[2]);
    const v_float32x4 oz = splat(o_.z()), split = splat(material(id).split_z);
    for (int c = c0; c < c1; c += 4) {
      const auto [x, y] = xy(c);
      const v_float32x4 high = cv::v_fma(cv::v_load(t + c), dz_.at(x, y), oz) > split;
      put(c, cv::v_select(high, b1, b0), cv::v_select(high, g1, g0), cv::v_select(high, r1, r0));
    }
  }

 private:
  // Rooms and lights with every number in all four lanes, ready for the four-pixel loops.
  struct RoomFloor {
    Rgb floor;
    v_float32x4 x0, y0, x1, y1;
    v_float32x4 colour[3];
  };
  struct FrameLight {
    v_float32x4 x, y, z, nx, ny;  // position; a window's normal (horizontal)
    v_float32x4 intensity, inv_range2;
    bool window;
  };
  struct Material {
    Rgb color, color2;
    float split_z;
    bool emissive;
  };
  const Material& material(int id) const {
    return materials_[static_cast<size_t>(surfaces_[static_cast<size_t>(id)].prim)];
  }

  const Scene& scene_;
  const std::vector<Surface>& surfaces_;
  const raster::View& view_;
  V3 o_;
  raster::Lin4 dx_, dy_, dz_;  // the ray's world axes
  Rgb floor_, ceiling_;
  std::vector<RoomFloor> rooms_;
  std::vector<FrameLight> lights_;
  std::vector<Material> materials_;
};

// Shades bands of up to kBlock rows into a float colour buffer (B, G, R per pixel). One per
// thread: it holds that band's buffers.
class BandShader {
 public:
  BandShader(const Shader& shader, const CameraModel& cam, const V3& o)
      : sh_(shader), o_(o), w_(cam.width()), band_(kBlock, cam.stride()), e_(band_.xs.size()),
        colour_(static_cast<size_t>(kBlock * 3 * w_)) {}

  // The band's rows, rays, depths and ids, for raster::trace_band.
  raster::Band& rows() { return band_; }
  // Colours of rows [r0, r1) of the image, r1 − r0 ≤ kBlock, r0 a multiple of kBlock, after
  // raster::trace_band of the same rows.
  void shade(int r0, int r1) {
    r0_ = r0, r1_ = r1;
    exact_.clear();
    for (int x = 0; x < w_; x += kBlock) block(x, r0, kBlock);
    light_exact();
    for (int r = r0; r < r1; ++r) colour_row(r);
  }
  // B, G, R floats of row r (one of the last shade()'s rows), 3 · width() of them.
  const float* colour(int r) const { return colour_.data() + static_cast<size_t>((r - r0_) * 3 * w_); }

 private:
  size_t at(int c, int r) const { return band_.at(c, r); }
  float& e(int c, int r) { return e_[at(c, r)]; }

  [[gnu::always_inline]] V3 point(int c, int r, V3& d) const {
    d = sh_.direction(band_.xs[at(c, r)], band_.ys[at(c, r)]);
    return o_ + band_.depth[at(c, r)] * d;
  }

  // Irradiance of block [x0, x0 + n) × [y0, y0 + n): interpolated, or queued pixel by pixel.
  void block(int x0, int y0, int n) {
    const int x1 = std::min(x0 + n, w_), y1 = std::min(y0 + n, r1_);
    const bool whole = x1 - x0 == n && y1 - y0 == n;
    const int s = band_.id[at(x0, y0)];
    bool uniform = whole;
    if (whole) {  // n is 4 or 8, x0 a multiple of 4
      const cv::v_int32x4 sv = cv::v_setall_s32(s);
      cv::v_int32x4 same = cv::v_setall_s32(-1);
      for (int r = y0; r < y1; ++r)
        for (int c = x0; c < x1; c += 4) same = same & (cv::v_load(band_.id.data() + at(c, r)) == sv);
      uniform = cv::v_check_all(same);
    }
    if (uniform && !sh_.lit(s)) {
      for (int r = y0; r < y1; ++r) std::fill(&e(x0, r), &e(x0, r) + (x1 - x0), 1.f);
      return;
    }
    if (uniform && interpolated(x0, y0, x1, y1, s)) return;
    if (whole && n > kMinBlock) {
      const int h = n / 2;
      for (int dy : {0, h})
        for (int dx : {0, h}) block(x0 + dx, y0 + dy, h);
      return;
    }
    for (int r = y0; r < y1; ++r)
      for (int c = x0; c < x1; ++c) {
        if (sh_.lit(band_.id[at(c, r)])) exact_.push_back({c, r});
        else e(c, r) = 1;
      }
  }

  // One surface over the block: irradiance bilinear between its four corner pixels if the light
  // varies slowly enough across it (kSmooth); false, and nothing filled, if not.
  bool interpolated(int x0, int y0, int x1, int y1, int id) {
    const std::pair<int, int> corners[4] = {{x0, y0}, {x1 - 1, y0}, {x0, y1 - 1}, {x1 - 1, y1 - 1}};
    alignas(16) float lit[4], near2[4], q[12];
    v_float32x4 p[3], n[3];
    lanes(corners, p, n);
    v_float32x4 nearest2;
    cv::v_store(lit, sh_.irradiance4(p, n, nearest2));
    cv::v_store(near2, nearest2);
    for (int a = 0; a < 3; ++a) cv::v_store(q + 4 * a, p[a]);
    auto dist2 = [&](int i, int j) {
      float s2 = 0;
      for (int a = 0; a < 3; ++a) s2 += (q[4 * a + i] - q[4 * a + j]) * (q[4 * a + i] - q[4 * a + j]);
      return s2;
    };
    const float extent2 = std::max(dist2(3, 0), dist2(1, 2));
    const float radius = sh_.radius(id);
    const float scale2 = std::min({near2[0], near2[1], near2[2], near2[3], radius * radius});
    if (!(extent2 <= kSmooth * kSmooth * scale2)) return false;
    const float e00 = lit[0], e10 = lit[1], e01 = lit[2], e11 = lit[3];
    const float inv_w = 1.f / static_cast<float>(x1 - 1 - x0), inv_h = 1.f / static_cast<float>(y1 - 1 - y0);
    const v_float32x4 step = v_float32x4(0, 1, 2, 3) * splat(inv_w);
    for (int r = y0; r < y1; ++r) {
      const float fy = static_cast<float>(r - y0) * inv_h;
      const float left = e00 + (e01 - e00) * fy, right = e10 + (e11 - e10) * fy;
      for (int c = 0; c < x1 - x0; c += 4)  // whole blocks are 4 or 8 wide
        cv::v_store(&e(x0 + c, r),
                    cv::v_fma(splat(right - left), step + splat(static_cast<float>(c) * inv_w), splat(left)));
    }
    return true;
  }

  // Points and normals of four pixels (col, row) in SIMD lanes.
  void lanes(const std::pair<int, int>* px, v_float32x4 p[3], v_float32x4 n[3]) const {
    alignas(16) float x[4], y[4], t[4];
    int ids[4];
    for (int j = 0; j < 4; ++j) {
      const auto [c, r] = px[j];
      const size_t i = at(c, r);
      x[j] = band_.xs[i], y[j] = band_.ys[i], t[j] = band_.depth[i], ids[j] = band_.id[i];
    }
    v_float32x4 d[3];
    sh_.directions4(cv::v_load(x), cv::v_load(y), d);
    sh_.points4(d, cv::v_load(t), p);
    if (ids[1] == ids[0] && ids[2] == ids[0] && ids[3] == ids[0]) return sh_.normals4(ids[0], p, d, n);
    alignas(16) float pa[12], da[12], na[12];
    for (int a = 0; a < 3; ++a) cv::v_store(pa + 4 * a, p[a]), cv::v_store(da + 4 * a, d[a]);
    for (int j = 0; j < 4; ++j) {
      const V3 m = sh_.normal(ids[j], V3(pa[j], pa[4 + j], pa[8 + j]), V3(da[j], da[4 + j], da[8 + j]));
      for (int a = 0; a < 3; ++a) na[4 * a + j] = m[a];
    }
    for (int a = 0; a < 3; ++a) n[a] = cv::v_load(na + 4 * a);
  }

  // The queued pixels, four at a time.
  void light_exact() {
    const size_t count = exact_.size();
    while (exact_.size() % 4) exact_.push_back(exact_.back());
    for (size_t k = 0; k < count; k += 4) {
      alignas(16) float lit[4];
      v_float32x4 p[3], n[3], nearest2;
      lanes(exact_.data() + k, p, n);
      cv::v_store(lit, sh_.irradiance4(p, n, nearest2));
      for (size_t j = 0; j < 4 && k + j < count; ++j) e(exact_[k + j].first, exact_[k + j].second) = lit[j];
    }
  }

  void colour_pixel(int c, int r, float* out) const {
    const int id = band_.id[at(c, r)];
    if (id == kSky) {
      out[0] = out[1] = out[2] = 0;
      return;
    }
    V3 d;
    const Rgb a = sh_.albedo(id, point(c, r, d));
    const float light = e_[at(c, r)];
    out[0] = a[0] * light, out[1] = a[1] * light, out[2] = a[2] * light;
  }

  // Runs of pixels that show one thing, four at a time; the ends of runs one by one.
  void colour_row(int r) {
    float* out = colour_.data() + static_cast<size_t>((r - r0_) * 3 * w_);
    const size_t row = at(0, r);
    const int* ids = band_.id.data() + row;
    const float *xs = band_.xs.data() + row, *ys = band_.ys.data() + row, *t = band_.depth.data() + row;
    const float* light = &e(0, r);
    for (int c = 0; c < w_;) {
      const int id = ids[c];
      int end = c + 1;
      while (end < w_ && ids[end] == id) ++end;
      const int body0 = std::min(end, (c + 3) / 4 * 4), body1 = std::max(body0, end / 4 * 4);
      for (; c < body0; ++c) colour_pixel(c, r, out + 3 * c);
      if (body1 > body0) sh_.colour_run(id, body0, body1, xs, ys, t, light, out);
      for (c = body1; c < end; ++c) colour_pixel(c, r, out + 3 * c);
    }
  }

  const Shader& sh_;
  V3 o_;
  int w_, r0_ = 0, r1_ = 0;
  raster::Band band_;
  std::vector<float> e_;                    // irradiance factor per pixel of the band (1 for unlit pixels)
  std::vector<float> colour_;               // B, G, R per pixel of the band
  std::vector<std::pair<int, int>> exact_;  // (col, row) of the pixels lit one by one
};

// ---- bytes and noise. `noise` holds the noise samples (N(0, 1) × 32) of the n bytes, `scale`
// turns them into grey levels.

// Sixteen signed bytes of noise, as four float vectors times `scale`.
struct Noise16 {
  v_float32x4 q0, q1, q2, q3;
  Noise16(const int8_t* noise, const v_float32x4& scale) {
    cv::v_int16x8 lo, hi;
    cv::v_expand(cv::v_load(noise), lo, hi);
    cv::v_int32x4 a, b, c, d;
    cv::v_expand(lo, a, b);
    cv::v_expand(hi, c, d);
    q0 = cv::v_cvt_f32(a) * scale, q1 = cv::v_cvt_f32(b) * scale, q2 = cv::v_cvt_f32(c) * scale,
    q3 = cv::v_cvt_f32(d) * scale;
  }
};

inline cv::v_uint8x16 pack16(const v_float32x4& a, const v_float32x4& b, const v_float32x4& c, const v_float32x4& d) {
  return cv::v_pack_u(cv::v_pack(cv::v_round(a), cv::v_round(b)), cv::v_pack(cv::v_round(c), cv::v_round(d)));
}

// Colours in [0, 1] (+ noise, if any) → bytes, rounded and saturated.
inline void colour_to_bytes(const float* colour, const int8_t* noise, float scale, uint8_t* out, int n) {
  const v_float32x4 k255 = splat(255), vs = splat(scale);
  int j = 0;
  for (; j + 16 <= n; j += 16) {
    v_float32x4 a = cv::v_load(colour + j) * k255, b = cv::v_load(colour + j + 4) * k255;
    v_float32x4 c = cv::v_load(colour + j + 8) * k255, d = cv::v_load(colour + j + 12) * k255;
    if (noise) {
      const Noise16 z(noise + j, vs);
      a = a + z.q0, b = b + z.q1, c = c + z.q2, d = d + z.q3;
    }
    cv::v_store(out + j, pack16(a, b, c, d));
  }
  for (; j < n; ++j) out[j] = cv::saturate_cast<uint8_t>(colour[j] * 255.f + (noise ? scale * noise[j] : 0.f));
}

// Bytes + noise → bytes, rounded and saturated (noise after the motion blur).
inline void add_noise(const int8_t* noise, float scale, uint8_t* bytes, int n) {
  const v_float32x4 vs = splat(scale);
  int j = 0;
  for (; j + 16 <= n; j += 16) {
    const Noise16 z(noise + j, vs);
    cv::v_uint16x8 lo, hi;
    cv::v_expand(cv::v_load(bytes + j), lo, hi);
    cv::v_uint32x4 a, b, c, d;
    cv::v_expand(lo, a, b);
    cv::v_expand(hi, c, d);
    auto f = [](const cv::v_uint32x4& v) { return cv::v_cvt_f32(cv::v_reinterpret_as_s32(v)); };
    cv::v_store(bytes + j, pack16(f(a) + z.q0, f(b) + z.q1, f(c) + z.q2, f(d) + z.q3));
  }
  for (; j < n; ++j) bytes[j] = cv::saturate_cast<uint8_t>(bytes[j] + scale * noise[j]);
}

}  // namespace fovea::sim::shading
