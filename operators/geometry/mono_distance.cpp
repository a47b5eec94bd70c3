#include "operators/geometry/mono_distance.hpp"

#include "operators/geometry/person_geometry.hpp"

namespace fovea::ops {

NodeSpec MonoDistance::spec() {
  SpecBuilder b("geometry.mono_distance", "Distance and direction of the person from the shirt blob's height.");
  b.input(kBlobs, "blobs", InputMode::trigger, "the tracked person")
      .input(kPtu, "ptu", InputMode::latest, "PTU position when the frame carries no capture pose", true)
      .output(kGoal, "goal", "relative goal: heading and horizontal distance from the base")
      .output(kDistance, "distance", "{distance, heading, z, point, height_px}");
  declare_robot(b)
      .choice("camera", "left", {"left", "right"}, "camera whose image the blobs come from")
      .number("shirt_height", 0.35, 0.05, 2, "assumed height of the shirt (m)", true)
      .number("keep_distance", 0, 0, 20, "keep distance set on the goal (m); 0 = motion.control's own", true)
      .text("color", "person", "blob to use (\"\" = any; the largest)", true)
      .integer("stop_after", 0, 0, 1000,
               "frames in a row without the person after which a stop goal (distance 0) is sent; 0 = never", true);
  return b;
}

void MonoDistance::update(const Params& p) {
  shirt_height_ = p.get<double>("shirt_height");
  keep_distance_ = p.get<double>("keep_distance");
  color_ = p.get<std::string>("color");
  stop_after_ = p.get<int>("stop_after");
}

void MonoDistance::configure(const Params& p) {
  robot_ = load_robot(p);
  camera_ = p.get<std::string>("camera") == "right" ? 1 : 0;
  missed_ = 0;
  update(p);
}

void MonoDistance::process(Context& ctx) {
  const Blobs* blobs = ctx.in(kBlobs);
  if (!blobs) return;
  const Blob* b = pick_person(*blobs, color_);
  if (!b || b->bbox[3] < 1) {
    // Lost: stop once, where the robot is (heading 0, distance 0 is inside any keep distance).
    if (stop_after_ > 0 && ++missed_ == stop_after_ + 1) {
      Goal stop;
      if (keep_distance_ > 0) stop.keep_distance = keep_distance_;
      ctx.out(kGoal, stop);
    }
    return;
  }
  missed_ = 0;
  const CameraIntrinsics& cam = camera_ == 0 ? robot_.left : robot_.right;
  const double u = b->centroid[0];
  // Pixel centres are integers (OpenCV), so the shirt's edges lie half a pixel outside its rows.
  const Eigen::Vector2d top = normalised(cam, u, b->bbox[1] - 0.5);
  const Eigen::Vector2d bottom = normalised(cam, u, b->bbox[1] + b->bbox[3] - 0.5);
  const double z = shirt_height_ / (bottom.y() - top.y());  // paper §4.4: z = f·H/h
  const Eigen::Vector2d c = normalised(cam, u, b->centroid[1]);
  std::optional<double> keep;
  if (keep_distance_ > 0) keep = keep_distance_;
  PersonFix fix = person_fix(robot_, {c.x() * z, c.y() * z, z}, camera_, capture_pan_tilt(ctx, ctx.in(kPtu)), keep,
                             {{"height_px", b->bbox[3]}});
  ctx.out(kGoal, fix.goal);
  ctx.out(kDistance, JsonValue{std::move(fix.report)});
}

}  // namespace fovea::ops
