#pragma once
// The robot description (DESIGN §13): mounting chain, limits, laser and footprint from a JSON file
// under graphs/robots/, and the intrinsics of each camera from an OpenCV FileStorage YAML file (as
// calibrateCamera writes them: camera_matrix, distortion_coefficients, image_width, image_height).
//
// Frames (REP 103, SI units): base on the floor under the robot's centre, x forward, y left, z up.
// The PTU frame sits at `ptu.mount` on the base; pan turns about its z axis (pan > 0 = left), tilt
// about its −y axis (tilt > 0 = up). The stereo pair's centre sits at `cameras.mount` in the tilted
// frame, the left camera at +baseline/2 along y, the right one at −baseline/2; each camera's
// optical frame looks along the body x axis (optical z forward, x right, y down).

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "engine/diagnostic.hpp"

namespace fovea {

struct Mount {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();  // roll, pitch, yaw (rad), applied z-y-x
  Eigen::Isometry3d transform() const;
};

struct CameraIntrinsics {
  std::string file;
  int width = 640, height = 480;
  cv::Matx33d K = cv::Matx33d::eye();
  std::vector<double> dist;  // k1 k2 p1 p2 [k3]; empty = none
};

struct BaseLimits {
  double max_v = 0.8, max_w = 1.5;        // m/s, rad/s
  double max_acc = 0.8, max_alpha = 2.0;  // m/s², rad/s²
};

struct PtuAxisLimits {
  double min = -1, max = 1;           // rad
  double max_speed = 1, max_acc = 2;  // rad/s, rad/s²
};

struct LaserSpec {
  Mount mount;
  double angle_min = -1.5708, angle_max = 1.5708;
  int beams = 181;
  double range_min = 0.05, range_max = 8;
  double noise = 0;  // range standard deviation (m)
  double rate = 5;   // scans per second
};

struct RobotDescription {
  std::string file, name;
  double footprint_radius = 0.27;
  BaseLimits base;
  Mount ptu_mount;
  PtuAxisLimits pan, tilt;
  Mount camera_mount;  // stereo pair centre in the tilted PTU frame
  double baseline = 0.12;
  CameraIntrinsics left, right;
  LaserSpec laser;
};

// Loads a robot description and the camera files it names (relative to the description's folder).
// Returns every problem with the file and JSON pointer.
Diagnostics load_robot_description(const std::filesystem::path& file, RobotDescription& out);
Diagnostics load_camera_intrinsics(const std::filesystem::path& file, CameraIntrinsics& out);

// Base frame → optical frame of a camera (0 = left, 1 = right) for a PTU position.
Eigen::Isometry3d base_to_camera(const RobotDescription& robot, double pan, double tilt, int camera);
// Planar pose (x, y, heading) as a 3-D transform.
Eigen::Isometry3d planar(double x, double y, double heading);

}  // namespace fovea
