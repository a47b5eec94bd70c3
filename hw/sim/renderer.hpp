#pragma once
// A pinhole camera renderer for the simulated world: per pixel, a ray through the undistorted
// direction of that pixel (cv::undistortPoints on a grid every 8 pixels, computed once, bilinear
// in between: the image obeys the model of cv::projectPoints to 0.005 px), intersected with the
// floor, the ceiling and the camera-facing surfaces of the primitives whose projected bounds cover
// the pixel (raster.hpp, four pixels at a time); Lambertian shading from the ambient term, lamps
// and windows (no shadows), evaluated at the corners of 8×8 or 4×4 blocks that show one surface
// and interpolated inside them, exactly at the pixels of blocks that do not (shading.hpp); motion
// blur along the image motion of the centre pixel over the exposure; sensor noise from a fixed
// Gaussian table at a per-frame offset. Bands of 8 rows are shaded in parallel; each pixel's value
// depends only on its inputs and its own block, so the image is the same at every thread count.

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "robot/robot_description.hpp"
#include "hw/sim/scene.hpp"

namespace fovea::sim {

class CameraModel {
 public:
  explicit CameraModel(const fovea::CameraIntrinsics& intrinsics);
  int width() const { return w_; }
  int height() const { return h_; }
  const fovea::CameraIntrinsics& intrinsics() const { return in_; }
  // Undistorted normalised direction (x, y, 1) of pixel (col, row), camera optical frame:
  // bilinear between the exact directions at the corners of its grid cell (kRayGrid pixels).
  Eigen::Vector2f ray(int col, int row) const;
  // The same for a whole row into two arrays of stride() floats (the columns past width() repeat
  // the last one, so four-pixel kernels may run over them).
  void row_rays(int row, float* xs, float* ys) const;
  int stride() const { return stride_; }
  static constexpr int kRayGrid = 8;  // pixels; a multiple of 4 (row_rays fills four at a time)
  // Normalised coordinates → pixel, with distortion (the model cv::projectPoints uses).
  Eigen::Vector2d to_pixel(double x, double y) const;
  // Bounds of the normalised coordinates the image covers.
  const Eigen::Vector2d& ideal_lo() const { return lo_; }
  const Eigen::Vector2d& ideal_hi() const { return hi_; }

 private:
  fovea::CameraIntrinsics in_;
  int w_, h_, stride_;
  int grid_w_;                  // grid columns; row i, column j is pixel (j, i) · kRayGrid
  std::vector<float> gx_, gy_;  // undistorted x, y at the grid points
  Eigen::Vector2d lo_, hi_;
};

struct RenderSettings {
  double exposure = 0;  // s; 0 = no motion blur
  double noise = 0;     // grey levels (standard deviation)
  uint64_t noise_seed = 0;
  // Camera pose at the end of the exposure, for blur (identity-like: same as the capture pose).
  const Eigen::Isometry3d* pose_after_exposure = nullptr;
};

// Renders frames (BGR8) and remembers the last one's depth at the centre pixel (m, along the
// optical axis; 10 when it sees nothing), which sets its motion blur.
class Renderer {
 public:
  cv::Mat render(const Scene& scene, const CameraModel& cam, const Eigen::Isometry3d& camera_in_world,
                 const RenderSettings& settings);
  double last_centre_depth() const { return centre_depth_; }

 private:
  double centre_depth_ = 0;
};

}  // namespace fovea::sim
