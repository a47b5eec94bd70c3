#include "robot/camera_geometry.hpp"

#include <opencv2/calib3d.hpp>

namespace fovea {

std::optional<CameraView> camera_view(const RobotDescription& description, const Pose& pose, int camera) {
  if (!pose.tilt) return std::nullopt;
  CameraView view;
  view.intrinsics = camera == 0 ? &description.left : &description.right;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  if (pose.x && pose.y && pose.heading) {
    base = planar(*pose.x, *pose.y, *pose.heading);
    view.in_odometry = true;
  }
  view.optical_to_world = base * base_to_camera(description, pose.pan.value_or(0.0), *pose.tilt, camera);
  return view;
}

Eigen::Vector3d pixel_ray(const CameraView& view, double u, double v) {
  const CameraIntrinsics& in = *view.intrinsics;
  double x, y;  // normalised image coordinates
  if (in.dist.empty()) {
    x = (u - in.K(0, 2)) / in.K(0, 0);
    y = (v - in.K(1, 2)) / in.K(1, 1);
  } else {
    std::vector<cv::Point2d> px{{u, v}}, norm;
    cv::undistortPoints(px, norm, cv::Mat(in.K), in.dist);
    x = norm[0].x;
    y = norm[0].y;
  }
  return (view.optical_to_world.linear() * Eigen::Vector3d(x, y, 1)).normalized();
}

std::optional<Eigen::Vector3d> floor_point(const CameraView& view, double u, double v) {
  const Eigen::Vector3d d = pixel_ray(view, u, v);
  const Eigen::Vector3d o = camera_centre(view);
  if (d.z() > -1e-9 || o.z() <= 0) return std::nullopt;  // parallel to the floor or looking up
  return o + d * (-o.z() / d.z());
}

double optical_depth(const CameraView& view, const Eigen::Vector3d& world_point) {
  return (view.optical_to_world.inverse() * world_point).z();
}

double pixel_area_at(const CameraView& view, double depth) {
  const CameraIntrinsics& in = *view.intrinsics;
  return depth * depth / (in.K(0, 0) * in.K(1, 1));
}

}  // namespace fovea
