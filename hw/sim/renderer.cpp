#include "hw/sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace fovea::sim {

using V3 = Eigen::Vector3f;

namespace {

constexpr int kFloor = -1, kCeiling = -2, kSky = -3;
constexpr float kNear = 1e-3f;           // depth (m) below which nothing is drawn
constexpr size_t kNoiseTable = 1000003;  // prime: a frame's noise never lines up with its rows

// N(0, 1) × 32, clamped to ±4σ: sensor noise is a window of this table at a per-frame offset.
const std::vector<int8_t>& noise_table() {
  static const std::vector<int8_t> table = [] {
    std::vector<int8_t> t(kNoiseTable);
    std::mt19937_64 rng(0x5eed);
    std::normal_distribution<double> n(0, 32);
    for (auto& v : t) v = static_cast<int8_t>(std::clamp(std::lround(n(rng)), -127L, 127L));
    return t;
  }();
  return table;
}

struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) × [y0, y1)
  bool empty() const { return x0 >= x1 || y0 >= y1; }
};

// Pixel bounds of a primitive: its box clipped to the near plane, projected, mapped through the
// distortion along the boundary of the projected rectangle.
PixelRect pixel_rect(const Primitive& p, const Eigen::Matrix3f& Rt, const V3& o, const CameraModel& cam) {
  V3 corners[8];
  for (int i = 0; i < 8; ++i) {
    V3 w((i & 1) ? p.hi.x() : p.lo.x(), (i & 2) ? p.hi.y() : p.lo.y(), (i & 4) ? p.hi.z() : p.lo.z());
    corners[i] = Rt * (w - o);
  }
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  auto add = [&](const V3& c) {
    double x = c.x() / c.z(), y = c.y() / c.z();
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  };
  for (const auto& c : corners)
    if (c.z() >= kNear) add(c);
  for (int i = 0; i < 8; ++i)
    for (int bit : {1, 2, 4}) {
      int j = i | bit;
      if (j == i) continue;
      const V3 &a = corners[i], &b = corners[j];
      if ((a.z() < kNear) != (b.z() < kNear)) add(a + (b - a) * ((kNear - a.z()) / (b.z() - a.z())));
    }
  if (!(x0 <= x1)) return {};
  const auto &lo = cam.ideal_lo(), &hi = cam.ideal_hi();
  x0 = std::max(x0, lo.x()), y0 = std::max(y0, lo.y()), x1 = std::min(x1, hi.x()), y1 = std::min(y1, hi.y());
  if (x0 > x1 || y0 > y1) return {};
  double u0 = INFINITY, v0 = INFINITY, u1 = -INFINITY, v1 = -INFINITY;
  const int n = cam.intrinsics().dist.empty() ? 1 : 8;
  for (int k = 0; k <= n; ++k) {
    double f = static_cast<double>(k) / n;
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

// Nearest hit of one ray: floor, ceiling or nothing, then the primitives.
void trace_planes(const V3& o, const V3& d, float ceiling, float& t, int& id) {
  if (d.z() < -1e-9f) t = -o.z() / d.z(), id = kFloor;
  else if (d.z() > 1e-9f) t = (ceiling - o.z()) / d.z(), id = kCeiling;
  else t = INFINITY, id = kSky;
  if (t < kNear) t = INFINITY, id = kSky;  // camera under the floor or above the ceiling
}

}  // namespace

CameraModel::CameraModel(const hw::CameraIntrinsics& intrinsics)
    : in_(intrinsics), w_(intrinsics.width), h_(intrinsics.height) {
  std::vector<cv::Point2d> px;
  px.reserve(static_cast<size_t>(w_ * h_));
  for (int r = 0; r < h_; ++r)
    for (int c = 0; c < w_; ++c) px.emplace_back(c, r);
  std::vector<cv::Point2d> norm;
  cv::Mat K(in_.K);
  if (in_.dist.empty()) {
    for (const auto& p : px) norm.emplace_back((p.x - in_.K(0, 2)) / in_.K(0, 0), (p.y - in_.K(1, 2)) / in_.K(1, 1));
  } else {
    cv::undistortPoints(px, norm, K, in_.dist, cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-14));
  }
  rays_.resize(norm.size());
  lo_ = Eigen::Vector2d::Constant(INFINITY);
  hi_ = Eigen::Vector2d::Constant(-INFINITY);
  for (size_t i = 0; i < norm.size(); ++i) {
    rays_[i] = Eigen::Vector2f(static_cast<float>(norm[i].x), static_cast<float>(norm[i].y));
    lo_ = lo_.cwiseMin(Eigen::Vector2d(norm[i].x, norm[i].y));
    hi_ = hi_.cwiseMax(Eigen::Vector2d(norm[i].x, norm[i].y));
  }
  Eigen::Vector2d margin = (hi_ - lo_) * 0.01;
  lo_ -= margin;
  hi_ += margin;
}

Eigen::Vector2d CameraModel::to_pixel(double x, double y) const {
  double xd = x, yd = y;
  if (!in_.dist.empty()) {
    const auto& k = in_.dist;
    double r2 = x * x + y * y;
    double radial = 1 + k[0] * r2 + k[1] * r2 * r2 + (k.size() > 4 ? k[4] * r2 * r2 * r2 : 0);
    xd = x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x);
    yd = y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y;
  }
  return {in_.K(0, 0) * xd + in_.K(0, 1) * yd + in_.K(0, 2), in_.K(1, 1) * yd + in_.K(1, 2)};
}

cv::Mat Renderer::render(const Scene& scene, const CameraModel& cam, const Eigen::Isometry3d& camera_in_world,
                         const RenderSettings& settings) {
  const int W = cam.width(), H = cam.height();
  const Eigen::Matrix3f R = camera_in_world.linear().cast<float>();
  const Eigen::Matrix3f Rt = R.transpose();
  const V3 o = camera_in_world.translation().cast<float>();
  depth_.resize(static_cast<size_t>(W * H));
  id_.resize(static_cast<size_t>(W * H));
  std::vector<PixelRect> rects(scene.prims.size());
  for (size_t i = 0; i < scene.prims.size(); ++i) rects[i] = pixel_rect(scene.prims[i], Rt, o, cam);

  // Depth at the centre pixel decides the motion blur (and so whether noise goes in after it).
  {
    const Eigen::Vector2f& r = cam.ray(W / 2, H / 2);
    V3 d = R * V3(r.x(), r.y(), 1);
    float t;
    int id;
    trace_planes(o, d, scene.ceiling_height, t, id);
    for (const auto& p : scene.prims) {
      float ti;
      if (p.intersect(o, d, kNear, ti) && ti < t) t = ti;
    }
    centre_depth_ = std::isfinite(t) ? t : 10.0;
  }
  Eigen::Vector2d blur = Eigen::Vector2d::Zero();
  if (settings.exposure > 0 && settings.pose_after_exposure) {
    const Eigen::Vector2f& r = cam.ray(W / 2, H / 2);
    Eigen::Vector3d pw = camera_in_world * (Eigen::Vector3d(r.x(), r.y(), 1) * centre_depth_);
    Eigen::Vector3d pc = settings.pose_after_exposure->inverse() * pw;
    if (pc.z() > kNear) blur = cam.to_pixel(pc.x() / pc.z(), pc.y() / pc.z()) - cam.to_pixel(r.x(), r.y());
  }
  const bool blurred = blur.norm() >= 0.5;
  const auto& noise = noise_table();
  const size_t noise_offset = static_cast<size_t>(settings.noise_seed % kNoiseTable);
  const float noise_scale = static_cast<float>(settings.noise / 32.0);

  cv::Mat img(H, W, CV_8UC3);
  const int bands = std::min(H, 24);
  cv::parallel_for_(
      cv::Range(0, bands),
      [&](const cv::Range& range) {
        for (int band = range.start; band < range.end; ++band) {
          int r0 = band * H / bands, r1 = (band + 1) * H / bands;
          for (int row = r0; row < r1; ++row)
            for (int col = 0; col < W; ++col) {
              const Eigen::Vector2f& r = cam.ray(col, row);
              auto i = static_cast<size_t>(row * W + col);
              trace_planes(o, R * V3(r.x(), r.y(), 1), scene.ceiling_height, depth_[i], id_[i]);
            }
          for (size_t k = 0; k < scene.prims.size(); ++k) {
            const PixelRect& pr = rects[k];
            if (pr.empty() || pr.y1 <= r0 || pr.y0 >= r1) continue;
            const Primitive& p = scene.prims[k];
            for (int row = std::max(r0, pr.y0); row < std::min(r1, pr.y1); ++row)
              for (int col = pr.x0; col < pr.x1; ++col) {
                const Eigen::Vector2f& r = cam.ray(col, row);
                auto i = static_cast<size_t>(row * W + col);
                float t;
                if (p.intersect(o, R * V3(r.x(), r.y(), 1), kNear, t) && t < depth_[i])
                  depth_[i] = t, id_[i] = static_cast<int>(k);
              }
          }
          for (int row = r0; row < r1; ++row) {
            auto* out = img.ptr<uint8_t>(row);
            size_t ni = (noise_offset + static_cast<size_t>(row) * static_cast<size_t>(W) * 3) % kNoiseTable;
            for (int col = 0; col < W; ++col) {
              auto i = static_cast<size_t>(row * W + col);
              const Eigen::Vector2f& r = cam.ray(col, row);
              V3 d = R * V3(r.x(), r.y(), 1);
              float t = depth_[i];
              int id = id_[i];
              Color c = Color::Zero();
              if (id != kSky) {
                V3 p = o + t * d;
                if (id == kFloor) {
                  int tile = (static_cast<int>(std::floor(p.x() * 2)) + static_cast<int>(std::floor(p.y() * 2))) & 1;
                  c = scene.floor_color(p.x(), p.y()) * (tile ? 0.9 : 1.0) * scene.light_at(p, V3::UnitZ());
                } else if (id == kCeiling) {
                  c = scene.ceiling * scene.light_at(p, -V3::UnitZ());
                } else {
                  const Primitive& pr = scene.prims[static_cast<size_t>(id)];
                  if (pr.emissive) {
                    c = pr.color_at(p);
                  } else {
                    V3 n = pr.normal_at(p);
                    if (n.dot(d) > 0) n = -n;
                    c = pr.color_at(p) * scene.light_at(p, n);
                  }
                }
              }
              for (int ch = 0; ch < 3; ++ch) {
                float v = static_cast<float>(c[ch]) * 255.f;
                if (!blurred && noise_scale > 0) {
                  v += noise_scale * static_cast<float>(noise[ni]);
                  if (++ni == kNoiseTable) ni = 0;
                }
                out[col * 3 + ch] = static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
              }
            }
          }
        }
      },
      bands);

  if (blurred) {
    double len = blur.norm();
    int k = 2 * static_cast<int>(std::ceil(std::min(len, 60.0) / 2)) + 1;
    cv::Mat kernel = cv::Mat::zeros(k, k, CV_32F);
    cv::Point2d c(k / 2, k / 2), half = cv::Point2d(blur.x(), blur.y()) * (std::min(len, 60.0) / len / 2);
    cv::line(kernel, c - half, c + half, cv::Scalar(1), 1, cv::LINE_AA);
    kernel /= cv::sum(kernel)[0];
    cv::filter2D(img, img, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
    if (noise_scale > 0) {
      cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& rows) {
        for (int row = rows.start; row < rows.end; ++row) {
          auto* out = img.ptr<uint8_t>(row);
          size_t ni = (noise_offset + static_cast<size_t>(row) * static_cast<size_t>(W) * 3) % kNoiseTable;
          for (int j = 0; j < W * 3; ++j) {
            out[j] = static_cast<uint8_t>(
                std::clamp(std::lround(out[j] + noise_scale * static_cast<float>(noise[ni])), 0L, 255L));
            if (++ni == kNoiseTable) ni = 0;
          }
        }
      });
    }
  }
  return img;
}

}  // namespace fovea::sim
