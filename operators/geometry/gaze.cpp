#include "operators/geometry/gaze.hpp"

#include <cmath>

#include "operators/geometry/person_geometry.hpp"

namespace fovea::ops {

NodeSpec GazeController::spec() {
  SpecBuilder b("geometry.gaze", "Gaze holding: PTU increment towards the tracked person (paper §4.4).");
  b.input(kBlobs, "blobs", InputMode::trigger, "the tracked person")
      .input(kPtu, "ptu", InputMode::latest, "reference capture: PTU position when the frame carries no capture pose", true)
      .output(kCmd, "cmd", "relative pan/tilt increment (rad; pan > 0 left, tilt > 0 up)");
  declare_robot(b)
      .choice("camera", "left", {"left", "right"}, "camera whose image the blobs come from")
      .number("gain", 1, 0, 2, "fraction of the increment commanded", true)
      .number("deadband", 0.01, 0, 0.5, "smaller increments (rad) are not commanded", true)
      .flag("tilt", true, "false: pan only", true)
      .text("color", "person", "blob to follow (\"\" = any; the largest)", true)
      .choice("reference", "ptu", {"ptu", "capture"},
              "ptu: relative increment; capture: absolute target = the frame's capture pan/tilt + increment", true);
  return b;
}

void GazeController::read(const Params& p) {
  gain_ = p.get<double>("gain");
  deadband_ = p.get<double>("deadband");
  tilt_ = p.get<bool>("tilt");
  color_ = p.get<std::string>("color");
  from_capture_ = p.get<std::string>("reference") == "capture";
}

void GazeController::configure(const Params& p) {
  const RobotDescription robot = load_robot(p);
  const CameraIntrinsics& cam = p.get<std::string>("camera") == "right" ? robot.right : robot.left;
  width_ = cam.width;
  height_ = cam.height;
  fov_x_ = 2 * std::atan(width_ / (2 * cam.K(0, 0)));
  fov_y_ = 2 * std::atan(height_ / (2 * cam.K(1, 1)));
  read(p);
}

void GazeController::update(const Params& p) { read(p); }

void GazeController::process(Context& ctx) {
  const Blobs* blobs = ctx.in(kBlobs);
  if (!blobs) return;
  const Blob* person = pick_person(*blobs, color_);
  if (!person) return;
  auto increment = [&](double at, double size, double fov) {
    const double alpha = (size / 2 - at) / size * fov;  // paper §4.4
    return std::abs(alpha) < deadband_ ? 0.0 : gain_ * alpha;
  };
  PtuCmd cmd;
  cmd.mode = PtuCmd::Mode::relative;
  cmd.pan = increment(person->centroid[0], width_, fov_x_);
  cmd.tilt = tilt_ ? increment(person->centroid[1], height_, fov_y_) : 0.0;
  const Pose& pose = ctx.wave().pose;
  const PtuState* latest = ctx.in(kPtu);
  if (from_capture_ && (pose.tilt || latest)) {
    const auto [pan, tilt] = capture_pan_tilt(ctx, latest);
    cmd.mode = PtuCmd::Mode::absolute;
    cmd.pan += pan;
    cmd.tilt = tilt_ ? cmd.tilt + tilt : tilt;
  }
  ctx.out(kCmd, cmd);
}

}  // namespace fovea::ops
