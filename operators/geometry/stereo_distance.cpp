#include "operators/geometry/stereo_distance.hpp"

#include <cmath>

#include "operators/geometry/person_geometry.hpp"

namespace fovea::ops {

NodeSpec StereoDistance::spec() {
  SpecBuilder b("geometry.stereo_distance", "Distance and direction of the person from blob centres in both images.");
  b.input(kLeft, "left", InputMode::trigger, "the person in the left image")
      .input(kRight, "right", InputMode::trigger, "the person in the right image")
      .input(kPtu, "ptu", InputMode::latest, "PTU position when the frames carry no capture pose", true)
      .output(kGoal, "goal", "relative goal: heading and horizontal distance from the base")
      .output(kDistance, "distance", "{distance, heading, z, point, disparity}");
  declare_robot(b)
      .number("keep_distance", 0, 0, 20, "keep distance set on the goal (m); 0 = motion.control's own", true)
      .number("min_disparity", 1, 0.01, 1000, "smaller disparities (px) are rejected", true)
      .number("max_dy", 8, 0, 1000, "the two centres must lie this close to one row (px)", true)
      .text("color", "person", "blob to use (\"\" = any; the largest)", true);
  return b;
}

void StereoDistance::update(const Params& p) {
  keep_distance_ = p.get<double>("keep_distance");
  min_disparity_ = p.get<double>("min_disparity");
  max_dy_ = p.get<double>("max_dy");
  color_ = p.get<std::string>("color");
}

void StereoDistance::configure(const Params& p) {
  robot_ = load_robot(p);
  update(p);
}

void StereoDistance::process(Context& ctx) {
  const Blobs* left = ctx.in(kLeft);
  const Blobs* right = ctx.in(kRight);
  if (!left || !right) return;
  const Blob* l = pick_person(*left, color_);
  const Blob* r = pick_person(*right, color_);
  if (!l || !r) return;
  const Eigen::Vector2d nl = normalised(robot_.left, l->centroid[0], l->centroid[1]);
  const Eigen::Vector2d nr = normalised(robot_.right, r->centroid[0], r->centroid[1]);
  const double fx = robot_.left.K(0, 0), fy = robot_.left.K(1, 1);
  const double disparity = (nl.x() - nr.x()) * fx;  // pixels of the ideal (undistorted) camera
  if (disparity < min_disparity_ || std::abs(nl.y() - nr.y()) * fy > max_dy_) return;
  const double z = robot_.baseline * fx / disparity;  // paper §4.4: z = b·f/(x_l − x_r)
  const Eigen::Vector3d point(nl.x() * z, nl.y() * z, z);
  std::optional<double> keep;
  if (keep_distance_ > 0) keep = keep_distance_;
  PersonFix fix = person_fix(robot_, point, 0, capture_pan_tilt(ctx, ctx.in(kPtu)), keep, {{"disparity", disparity}});
  ctx.out(kGoal, fix.goal);
  ctx.out(kDistance, JsonValue{std::move(fix.report)});
}

}  // namespace fovea::ops
