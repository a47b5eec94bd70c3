#include "hw/laser_node.hpp"

#include "hw/device_params.hpp"
#include "hw/sim/sim_devices.hpp"

namespace fovea::hw {

NodeSpec Laser::spec() {
  SpecBuilder b("hw.laser", "planar laser scanner: one sweep per wave, stamped with the capture pose");
  b.source(SourceKind::live)
      .input(kBase, "base", InputMode::latest, "odometry pose stamped into the scan's capture pose", true)
      .output(kScan, "scan", "ranges (m) counter-clockwise from angle_min in the laser frame")
      .resource("laser:${backend}:${world}")
      .choice("backend", "sim", {"sim"}, "device back-end: sim (the simulated robot)");
  sim_backend_params(b);
  return b.number("rate", 0, 0, 100, "scans per second; 0 = the robot description's laser rate");
}

void Laser::configure(const Params& p) {
  device_ = sim::make_sim_laser(sim_world(p));
  rate_ = p.get<double>("rate") > 0 ? p.get<double>("rate") : device_->spec().rate;
}

void Laser::process(Context& ctx) {
  if (const BasePose* b = ctx.in(kBase)) {
    Pose pose;
    pose.x = b->x, pose.y = b->y, pose.heading = b->heading;
    ctx.set_pose(pose);
  }
  ctx.out(kScan, device_->scan(ctx.wave().stamp));
}

}  // namespace fovea::hw
