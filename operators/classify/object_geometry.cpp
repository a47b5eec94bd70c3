#include "operators/classify/object_geometry.hpp"

#include <cmath>

#include <opencv2/calib3d.hpp>

namespace fovea {

std::optional<RobotDescription> robot_param(const std::string& path) {
  if (path.empty()) return std::nullopt;
  RobotDescription robot;
  if (Diagnostics d = load_robot_description(path, robot); !d.empty()) {
    std::string msg = "robot: cannot use the robot description " + path;
    for (const auto& e : d) msg += "\n  " + format(e);
    throw ConfigError(msg);
  }
  return robot;
}

const Pose& frame_pose(const Context& ctx, int input) {
  const Packet& p = ctx.packet(input);
  return p && !p.meta().pose.empty() ? p.meta().pose : ctx.wave().pose;
}

std::array<double, 2> object_refpixel(const Blob& b) {
  // Pixel centres sit on integer coordinates: the bottom row's lower edge is at y + h - 0.5.
  return {b.bbox[0] + (b.bbox[2] - 1) / 2.0, b.bbox[1] + b.bbox[3] - 0.5};
}

std::array<double, 2> polar_from_base(const Eigen::Vector3d& p, const Pose& pose) {
  Eigen::Vector3d in_base = p;
  if (pose.x && pose.y && pose.heading) in_base = planar(*pose.x, *pose.y, *pose.heading).inverse() * p;
  return {std::atan2(in_base.y(), in_base.x()), std::hypot(in_base.x(), in_base.y())};
}

void locate_object(Object& o, const CameraView& view, const Pose& pose) {
  const auto [u, v] = object_refpixel(o);
  const std::optional<Eigen::Vector3d> floor = floor_point(view, u, v);
  if (!floor) return;
  o.pos3d = std::array<double, 3>{floor->x(), floor->y(), floor->z()};
  o.distance = optical_depth(view, *floor);
  o.pos2d = polar_from_base(*floor, pose);
}

bool in_image(const CameraView& view, const Eigen::Vector3d& p) {
  const Eigen::Vector3d c = view.optical_to_world.inverse() * p;
  if (c.z() <= 1e-6) return false;
  const CameraIntrinsics& in = *view.intrinsics;
  std::vector<cv::Point3d> object{{c.x(), c.y(), c.z()}};
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(in.K), in.dist, image);
  // Far off-axis points fold back under strong distortion: require a sane normalised position too.
  const bool near_axis = std::abs(c.x() / c.z()) < 2 && std::abs(c.y() / c.z()) < 2;
  return near_axis && image[0].x >= -0.5 && image[0].x < in.width - 0.5 && image[0].y >= -0.5 &&
         image[0].y < in.height - 0.5;
}

}  // namespace fovea
