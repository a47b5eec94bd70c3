#pragma once
// hw.laser — the planar laser scanner (DESIGN §11).
//
// Inputs:   base (base_pose, latest, optional)  odometry pose stamped into each scan's pose, so
//                consumers know where the robot stood when the sweep was taken
// Outputs:  scan (scan)  ranges counter-clockwise from angle_min in the laser frame (the mount is
//                in the robot description); the packet carries the stamp and the capture pose
// Params:   backend (sim, default sim); world, scenario  sim back-end (hw/device_params.hpp)
//           rate (Hz, default 0 = the robot description's laser rate)
// Events:   none

#include <memory>

#include "engine/node.hpp"
#include "hw/devices.hpp"

namespace fovea::hw {

class Laser final : public Node {
 public:
  static constexpr In<BasePose> kBase{0};
  static constexpr Out<Scan> kScan{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;
  void finalize() override { device_.reset(); }
  double period() const override { return 1.0 / rate_; }

 private:
  std::unique_ptr<LaserDevice> device_;
  double rate_ = 5;
};

}  // namespace fovea::hw
