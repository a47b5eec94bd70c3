#include "hw/sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/calib3d.hpp>

#include "hw/sim/motion_blur.hpp"
#include "hw/sim/raster.hpp"
#include "hw/sim/shading.hpp"

namespace fovea::sim {

using V3 = Eigen::Vector3f;
using raster::kCeiling;
using raster::kFloor;
using raster::kNear;
using raster::kSky;
using raster::Surface;

namespace {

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

// Nearest hit of one ray: floor, ceiling or nothing, then the primitives.
void trace_planes(const V3& o, const V3& d, float ceiling, float& t, int& id) {
  if (d.z() < -1e-9f) t = -o.z() / d.z(), id = kFloor;
  else if (d.z() > 1e-9f) t = (ceiling - o.z()) / d.z(), id = kCeiling;
  else t = INFINITY, id = kSky;
  if (t < kNear) t = INFINITY, id = kSky;  // camera under the floor or above the ceiling
}

// The noise samples of row `row`'s bytes: a window of the table, copied into `wrapped` only
// where it runs past the table's end.
const int8_t* noise_row(size_t offset, int row, int width, std::vector<int8_t>& wrapped) {
  const auto& table = noise_table();
  const size_t n = static_cast<size_t>(width) * 3, start = (offset + static_cast<size_t>(row) * n) % kNoiseTable;
  if (start + n <= kNoiseTable) return table.data() + start;
  wrapped.resize(n);
  std::copy(table.begin() + static_cast<std::ptrdiff_t>(start), table.end(), wrapped.begin());
  std::copy_n(table.begin(), n - (kNoiseTable - start),
              wrapped.begin() + static_cast<std::ptrdiff_t>(kNoiseTable - start));
  return wrapped.data();
}

}  // namespace

CameraModel::CameraModel(const fovea::CameraIntrinsics& intrinsics)
    : in_(intrinsics), w_(intrinsics.width), h_(intrinsics.height), stride_((intrinsics.width + 3) / 4 * 4) {
  // The grid covers every pixel of the padded rows: its last column and row may lie past the image.
  grid_w_ = (stride_ - 1 + kRayGrid - 1) / kRayGrid + 1;
  const int grid_h = (h_ - 1 + kRayGrid - 1) / kRayGrid + 1;
  std::vector<cv::Point2d> px;
  for (int i = 0; i < grid_h; ++i)
    for (int j = 0; j < grid_w_; ++j) px.emplace_back(j * kRayGrid, i * kRayGrid);
  std::vector<cv::Point2d> norm;
  if (in_.dist.empty()) {
    for (const auto& p : px) norm.emplace_back((p.x - in_.K(0, 2)) / in_.K(0, 0), (p.y - in_.K(1, 2)) / in_.K(1, 1));
  } else {
    cv::undistortPoints(px, norm, cv::Mat(in_.K), in_.dist, cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-14));
  }
  lo_ = Eigen::Vector2d::Constant(INFINITY);
  hi_ = Eigen::Vector2d::Constant(-INFINITY);
  for (const auto& n : norm) {
    gx_.push_back(static_cast<float>(n.x));
    gy_.push_back(static_cast<float>(n.y));
    lo_ = lo_.cwiseMin(Eigen::Vector2d(n.x, n.y));
    hi_ = hi_.cwiseMax(Eigen::Vector2d(n.x, n.y));
  }
  Eigen::Vector2d margin = (hi_ - lo_) * 0.01;
  lo_ -= margin;
  hi_ += margin;
}

Eigen::Vector2f CameraModel::ray(int col, int row) const {
  const int i = row / kRayGrid, j = col / kRayGrid, i1 = std::min(i + 1, static_cast<int>(gx_.size()) / grid_w_ - 1);
  const float fy = i1 > i ? static_cast<float>(row - i * kRayGrid) / kRayGrid : 0.f;
  const float fx = static_cast<float>(col - j * kRayGrid) / kRayGrid;
  auto lerp2 = [&](const std::vector<float>& g) {
    auto at = [&](int a, int b) { return g[static_cast<size_t>(a * grid_w_ + b)]; };
    const float top = at(i, j) + (at(i, j + 1) - at(i, j)) * fx;
    const float bottom = at(i1, j) + (at(i1, j + 1) - at(i1, j)) * fx;
    return top + (bottom - top) * fy;
  };
  return {lerp2(gx_), lerp2(gy_)};
}

void CameraModel::row_rays(int row, float* xs, float* ys) const {
  static_assert(kRayGrid % 4 == 0, "row_rays fills four columns at a time within a grid cell");
  const int i = row / kRayGrid, i1 = std::min(i + 1, static_cast<int>(gx_.size()) / grid_w_ - 1);
  const float fy = i1 > i ? static_cast<float>(row - i * kRayGrid) / kRayGrid : 0.f;
  const cv::v_float32x4 step(0.f / kRayGrid, 1.f / kRayGrid, 2.f / kRayGrid, 3.f / kRayGrid);
  for (int j = 0; j + 1 < grid_w_; ++j) {
    // This row's values at grid columns j and j + 1, then bilinear across the cell, four at a time.
    auto row_at = [&](const std::vector<float>& g, int b) {
      const float top = g[static_cast<size_t>(i * grid_w_ + b)], bottom = g[static_cast<size_t>(i1 * grid_w_ + b)];
      return top + (bottom - top) * fy;
    };
    const float x0 = row_at(gx_, j), x1 = row_at(gx_, j + 1), y0 = row_at(gy_, j), y1 = row_at(gy_, j + 1);
    for (int c = 0; c < kRayGrid && j * kRayGrid + c < stride_; c += 4) {
      const cv::v_float32x4 f = step + cv::v_setall_f32(static_cast<float>(c) / kRayGrid);
      const int col = j * kRayGrid + c;
      cv::v_store(xs + col, cv::v_fma(cv::v_setall_f32(x1 - x0), f, cv::v_setall_f32(x0)));
      cv::v_store(ys + col, cv::v_fma(cv::v_setall_f32(y1 - y0), f, cv::v_setall_f32(y0)));
    }
  }
  for (int c = w_; c < stride_; ++c) xs[c] = xs[w_ - 1], ys[c] = ys[w_ - 1];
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
  const V3 o = camera_in_world.translation().cast<float>();
  const raster::View view(R, o, cam);
  std::vector<Surface> surfaces;
  view.build(scene, surfaces);

  // Depth at the centre pixel decides the motion blur (and so whether noise goes in after it).
  {
    const Eigen::Vector2f r = cam.ray(W / 2, H / 2);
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
  Eigen::Vector2d motion = Eigen::Vector2d::Zero();  // of the centre pixel over the exposure
  if (settings.exposure > 0 && settings.pose_after_exposure) {
    const Eigen::Vector2f r = cam.ray(W / 2, H / 2);
    Eigen::Vector3d pw = camera_in_world * (Eigen::Vector3d(r.x(), r.y(), 1) * centre_depth_);
    Eigen::Vector3d pc = settings.pose_after_exposure->inverse() * pw;
    if (pc.z() > kNear) motion = cam.to_pixel(pc.x() / pc.z(), pc.y() / pc.z()) - cam.to_pixel(r.x(), r.y());
  }
  const bool blurred = motion.norm() >= 0.5;
  const size_t noise_offset = static_cast<size_t>(settings.noise_seed % kNoiseTable);
  const float noise_scale = static_cast<float>(settings.noise / 32.0);

  cv::Mat img(H, W, CV_8UC3);
  const shading::Shader shader(scene, surfaces, view, o);
  const int block_rows = (H + shading::kBlock - 1) / shading::kBlock;
  const bool noise_now = noise_scale > 0 && !blurred;  // else after the blur
  cv::parallel_for_(
      cv::Range(0, block_rows),
      [&](const cv::Range& range) {
        shading::BandShader band(shader, cam, o);
        std::vector<int> here;  // surfaces that reach this band
        std::vector<int8_t> noise_bytes;
        for (int br = range.start; br < range.end; ++br) {
          const int r0 = br * shading::kBlock, r1 = std::min(H, r0 + shading::kBlock);
          raster::trace_band(view, surfaces, cam, o.z(), scene.ceiling_height, r0, r1, band.rows(), here);
          band.shade(r0, r1);
          for (int row = r0; row < r1; ++row)
            shading::colour_to_bytes(band.colour(row),
                                     noise_now ? noise_row(noise_offset, row, W, noise_bytes) : nullptr, noise_scale,
                                     img.ptr<uint8_t>(row), 3 * W);
        }
      },
      std::min(block_rows, 12));

  if (blurred) {
    img = blur::blurred(img, blur::line_taps(motion));
    if (noise_scale > 0) {
      cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& rows) {
        std::vector<int8_t> noise_bytes;
        for (int row = rows.start; row < rows.end; ++row) {
          shading::add_noise(noise_row(noise_offset, row, W, noise_bytes), noise_scale, img.ptr<uint8_t>(row), 3 * W);
        }
      });
    }
  }
  return img;
}

}  // namespace fovea::sim
