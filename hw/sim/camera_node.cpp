#include "hw/sim/camera_node.hpp"

#include "hw/sim/world_registry.hpp"

namespace fovea::sim {

NodeSpec SimCamera::spec() {
  return SpecBuilder("sim.camera", "camera in the simulated world (mono or stereo), on the PTU on the base")
      .source(SourceKind::live)
      .input(kPtu, "ptu", InputMode::latest, "PTU state stamped into the capture pose", true)
      .input(kBase, "base", InputMode::latest, "base pose stamped into the capture pose", true)
      .output(kImage, "image", "BGR8 frame (stereo: the left camera)")
      .output(kRight, "right", "BGR8 frame of the right camera (stereo only)")
      .text("world", "sim", "name of the registered simulated world (`fovea sim` registers \"sim\")")
      .path("scenario", "", "scenario file to load when no world of that name is registered")
      .choice("mode", "mono", {"mono", "stereo"}, "one camera or the stereo pair")
      .choice("eye", "left", {"left", "right"}, "mono: which camera of the pair")
      .number("rate", 0, 0, 1000, "frames per second; 0 = the scenario's camera rate")
      .number("noise", -1, -1, 100, "sensor noise σ (grey levels); -1 = the scenario's")
      .number("exposure", -1, -1, 1, "exposure (s) for motion blur; -1 = the scenario's, 0 = no blur")
      .flag("truth_pose", false, "stamp the simulator's true PTU/base state for inputs without a packet");
}

void SimCamera::configure(const Params& p) {
  world_ = find_or_load_world(p.get<std::string>("world"), p.get<std::string>("scenario"));
  const Scenario& s = world_->scenario();
  stereo_ = p.get<std::string>("mode") == "stereo";
  eye_ = p.get<std::string>("eye") == "right" ? 1 : 0;
  rate_ = p.get<double>("rate") > 0 ? p.get<double>("rate") : s.camera.rate;
  noise_ = p.get<double>("noise") >= 0 ? p.get<double>("noise") : s.camera.noise;
  exposure_ = p.get<double>("exposure") >= 0 ? p.get<double>("exposure") : s.camera.exposure;
  truth_pose_ = p.get<bool>("truth_pose");
  if (stereo_ || eye_ == 0) left_.emplace(s.robot.left);
  if (stereo_ || eye_ == 1) right_.emplace(s.robot.right);
}

cv::Mat SimCamera::render_eye(int eye, const Scene& scene, const RobotState& r, int64_t seq) {
  // Where the camera will be at the end of the exposure if the devices keep their speeds.
  BasePose b = r.pose;
  PtuState q = r.ptu;
  b.heading += b.w * exposure_;
  b.x += b.v * exposure_ * std::cos(r.pose.heading);
  b.y += b.v * exposure_ * std::sin(r.pose.heading);
  q.pan += q.pan_speed * exposure_;
  q.tilt += q.tilt_speed * exposure_;
  Eigen::Isometry3d after = world_->camera_pose(b, q, eye);
  RenderSettings rs;
  rs.exposure = exposure_;
  rs.noise = noise_;
  rs.noise_seed = mix_seed(world_->seed(), id(), seq, eye);
  rs.pose_after_exposure = &after;
  const CameraModel& cam = eye == 0 ? *left_ : *right_;
  return renderers_[eye].render(scene, cam, world_->camera_pose(r, eye), rs);
}

void SimCamera::process(Context& ctx) {
  double t = ctx.wave().stamp;
  if (t >= world_->duration() - 1e-9) {
    ctx.end_of_stream();
    return;
  }
  RobotState r = world_->robot_at(t);
  Pose pose;
  if (const PtuState* p = ctx.in(kPtu)) pose.pan = p->pan, pose.tilt = p->tilt;
  else if (truth_pose_) pose.pan = r.ptu.pan, pose.tilt = r.ptu.tilt;
  if (const BasePose* b = ctx.in(kBase)) pose.x = b->x, pose.y = b->y, pose.heading = b->heading;
  else if (truth_pose_) pose.x = r.odometry.x, pose.y = r.odometry.y, pose.heading = r.odometry.heading;
  ctx.set_pose(pose);
  Scene scene = world_->scene_at(t);
  int64_t seq = ctx.wave().seq;
  if (stereo_) {
    ctx.out(kImage, render_eye(0, scene, r, seq));
    ctx.out(kRight, render_eye(1, scene, r, seq));
  } else {
    ctx.out(kImage, render_eye(eye_, scene, r, seq));
  }
}

}  // namespace fovea::sim
