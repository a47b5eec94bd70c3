#pragma once
// Shared by the gaze and distance operators (paper §4.4): the robot description parameter, the
// person's blob in a list, the PTU position of a frame, and the person as a goal for motion.control.

#include <optional>
#include <utility>

#include <Eigen/Core>

#include "engine/node.hpp"
#include "robot/robot_description.hpp"

namespace fovea::ops {

// Adds the `robot` path parameter (required for these operators).
SpecBuilder& declare_robot(SpecBuilder& b);
// Loads it; ConfigError naming the file and each problem.
RobotDescription load_robot(const Params& p);

// The blob whose color is `color` ("" = any) with the most pixels, or nullptr.
const Blob* pick_person(const Blobs& blobs, const std::string& color);

// PTU pan and tilt at capture: the wave's pose, else the latest PTU state, else 0 (rad).
std::pair<double, double> capture_pan_tilt(const Context& ctx, const PtuState* latest);

// Undistorted normalised image coordinates (x/z, y/z in the optical frame) of pixel (u, v).
Eigen::Vector2d normalised(const CameraIntrinsics& camera, double u, double v);

// Where the person is: a point of camera `camera`'s optical frame in the base frame, as a
// relative goal (heading > 0 left, horizontal distance from the base origin) and as JSON
// {"distance", "heading", "z", "point": [x, y, z] (base frame)} plus `extra`.
struct PersonFix {
  Goal goal;
  json report;
};
PersonFix person_fix(const RobotDescription& robot, const Eigen::Vector3d& optical_point, int camera,
                     std::pair<double, double> pan_tilt, std::optional<double> keep_distance, json extra);

}  // namespace fovea::ops
