#include "operators/geometry/person_geometry.hpp"

#include <cmath>

#include "robot/camera_geometry.hpp"

namespace fovea::ops {

SpecBuilder& declare_robot(SpecBuilder& b) {
  return b.path("robot", "", "robot description (graphs/robots/*.json): camera intrinsics, baseline, mounting chain");
}

RobotDescription load_robot(const Params& p) {
  const auto file = p.get<std::string>("robot");
  if (file.empty()) throw ConfigError("robot: a robot description is needed (e.g. graphs/robots/b21.json)");
  RobotDescription robot;
  if (Diagnostics errors = load_robot_description(file, robot); !errors.empty()) {
    std::string all = "robot: cannot use the robot description " + file;
    for (const auto& e : errors) all += "\n  " + format(e);
    throw ConfigError(all);
  }
  return robot;
}

const Blob* pick_person(const Blobs& blobs, const std::string& color) {
  const Blob* best = nullptr;
  for (const auto& b : blobs)
    if ((color.empty() || b.color == color) && (!best || b.size > best->size)) best = &b;
  return best;
}

std::pair<double, double> capture_pan_tilt(const Context& ctx, const PtuState* latest) {
  const Pose& pose = ctx.wave().pose;
  if (pose.tilt) return {pose.pan.value_or(0.0), *pose.tilt};
  if (latest) return {latest->pan, latest->tilt};
  return {0.0, 0.0};
}

Eigen::Vector2d normalised(const CameraIntrinsics& camera, double u, double v) {
  CameraView optical;  // identity: the ray in the camera's own optical frame
  optical.intrinsics = &camera;
  const Eigen::Vector3d d = pixel_ray(optical, u, v);
  return {d.x() / d.z(), d.y() / d.z()};
}

PersonFix person_fix(const RobotDescription& robot, const Eigen::Vector3d& optical_point, int camera,
                     std::pair<double, double> pan_tilt, std::optional<double> keep_distance, json extra) {
  const Eigen::Vector3d p = base_to_camera(robot, pan_tilt.first, pan_tilt.second, camera) * optical_point;
  PersonFix fix;
  fix.goal.kind = Goal::Kind::relative;
  fix.goal.heading = std::atan2(p.y(), p.x());
  fix.goal.distance = std::hypot(p.x(), p.y());
  fix.goal.keep_distance = keep_distance;
  fix.report = std::move(extra);
  fix.report["distance"] = fix.goal.distance;
  fix.report["heading"] = fix.goal.heading;
  fix.report["z"] = optical_point.z();
  fix.report["point"] = {p.x(), p.y(), p.z()};
  return fix;
}

}  // namespace fovea::ops
