#pragma once
// A pinhole camera renderer for the simulated world: per pixel, a ray through the undistorted
// direction of that pixel (a table computed once from the intrinsics and distortion with
// cv::undistortPoints, so the image obeys the same model as cv::projectPoints), intersected with the
// primitives whose projected bounds cover the pixel, the floor and the ceiling; Lambertian shading
// from the ambient term, lamps and windows (no shadows); motion blur along the image motion of the
// centre pixel over the exposure; sensor noise from a fixed Gaussian table at a per-frame offset.
// Rows are shaded in parallel bands; each pixel's value depends only on its inputs, so the image
// is the same at every thread count.

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "hw/robot_description.hpp"
#include "hw/sim/scene.hpp"

namespace fovea::sim {

class CameraModel {
 public:
  explicit CameraModel(const hw::CameraIntrinsics& intrinsics);
  int width() const { return w_; }
  int height() const { return h_; }
  const hw::CameraIntrinsics& intrinsics() const { return in_; }
  // Undistorted normalised direction (x, y, 1) of pixel (col, row), camera optical frame.
  const Eigen::Vector2f& ray(int col, int row) const { return rays_[static_cast<size_t>(row * w_ + col)]; }
  // Normalised coordinates → pixel, with distortion (the model cv::projectPoints uses).
  Eigen::Vector2d to_pixel(double x, double y) const;
  // Bounds of the normalised coordinates the image covers.
  const Eigen::Vector2d& ideal_lo() const { return lo_; }
  const Eigen::Vector2d& ideal_hi() const { return hi_; }

 private:
  hw::CameraIntrinsics in_;
  int w_, h_;
  std::vector<Eigen::Vector2f> rays_;
  Eigen::Vector2d lo_, hi_;
};

struct RenderSettings {
  double exposure = 0;  // s; 0 = no motion blur
  double noise = 0;     // grey levels (standard deviation)
  uint64_t noise_seed = 0;
  // Camera pose at the end of the exposure, for blur (identity-like: same as the capture pose).
  const Eigen::Isometry3d* pose_after_exposure = nullptr;
};

// Renders one frame (BGR8). Holds its buffers between calls: one renderer per camera stream.
class Renderer {
 public:
  cv::Mat render(const Scene& scene, const CameraModel& cam, const Eigen::Isometry3d& camera_in_world,
                 const RenderSettings& settings);
  double last_centre_depth() const { return centre_depth_; }

 private:
  std::vector<float> depth_;
  std::vector<int> id_;
  double centre_depth_ = 0;
};

}  // namespace fovea::sim
