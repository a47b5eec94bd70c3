#pragma once
// Where a classified object stands, from the frame's camera view (robot/camera_geometry.hpp): the
// floor point under the blob's bottom centre (the paper's objects rest on a flat floor, §3.2), its
// depth from the camera, and its polar position in the base frame. Shared by classify.objects
// and objects.database so that both place an object the same way.

#include <array>
#include <optional>

#include <Eigen/Core>

#include "engine/node.hpp"
#include "engine/types.hpp"
#include "robot/camera_geometry.hpp"

namespace fovea {

// The `robot` parameter of these operators: nullopt for "", else the description, or ConfigError.
std::optional<RobotDescription> robot_param(const std::string& path);

// The capture pose of the frame an input packet came from (a harness or a replay may set it on
// the packet only), else the wave's.
const Pose& frame_pose(const Context& ctx, int input);

// The image point an object's position is measured at: bottom centre of its bounding box.
std::array<double, 2> object_refpixel(const Blob& blob);

// Fills pos3d, distance and pos2d; leaves them empty when the bottom centre is above the horizon.
void locate_object(Object& object, const CameraView& view, const Pose& pose);

// [bearing (rad, > 0 left), range (m)] of a world point from the base at `pose` (world = odometry
// when the pose has a base pose, else the base frame itself).
std::array<double, 2> polar_from_base(const Eigen::Vector3d& world_point, const Pose& pose);

// Whether a world point projects inside the camera's image (in front of the camera, distortion
// included).
bool in_image(const CameraView& view, const Eigen::Vector3d& world_point);

}  // namespace fovea
