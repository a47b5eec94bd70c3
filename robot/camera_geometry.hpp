#pragma once
// Camera geometry of one frame: the ray through a pixel, where it meets the floor, and the metric
// size of a pixel at a depth. Shared by the vision operators (blob realsize, object pos3d, gaze,
// monocular distance) so that they and the simulator agree on one mounting chain
// (robot/robot_description.hpp, DESIGN §13).
//
// The paper's objects rest on a flat floor, so the tilt angle fixes the distance of a floor
// point (§3.2); Fovea intersects the pixel's ray with the floor plane z = 0 through the full chain
// base → PTU (pan, tilt) → camera, with lens distortion removed.

#include <optional>

#include <Eigen/Geometry>

#include "engine/packet.hpp"
#include "robot/robot_description.hpp"

namespace fovea {

struct CameraView {
  Eigen::Isometry3d optical_to_world = Eigen::Isometry3d::Identity();
  const CameraIntrinsics* intrinsics = nullptr;  // owned by the RobotDescription
  bool in_odometry = false;  // world = odometry frame (the pose had a base pose), else base frame
};

// The view of `camera` (0 left, 1 right) at a capture pose. Needs the PTU tilt (a frame without
// a PTU state has no view: nullopt); a missing pan counts as 0, a missing base pose puts the
// world at the base frame. `description` must outlive the view.
std::optional<CameraView> camera_view(const RobotDescription& description, const Pose& pose, int camera = 0);

// Unit direction (world frame) of the ray through pixel (u, v), distortion removed.
Eigen::Vector3d pixel_ray(const CameraView& view, double u, double v);
// Where that ray meets the floor z = 0; nullopt at or above the horizon.
std::optional<Eigen::Vector3d> floor_point(const CameraView& view, double u, double v);
// Depth of a world point along the optical axis (m).
double optical_depth(const CameraView& view, const Eigen::Vector3d& world_point);
// Area (m²) one pixel covers on a plane facing the camera at `depth`: depth² / (fx · fy).
double pixel_area_at(const CameraView& view, double depth);
// World position of the camera's optical centre.
inline Eigen::Vector3d camera_centre(const CameraView& view) { return view.optical_to_world.translation(); }

}  // namespace fovea
