#pragma once
// hw.ptu — the pan-tilt unit that carries the cameras (DESIGN §11).
//
// Inputs:   cmd (ptu_cmd, latest, optional)  absolute, relative or velocity command; a command
//                deadline of 0.5 s with *hold* as its safe action: when no fresh command
//                arrives in time (between behaviours, after a failure) the PTU holds where it is
// Outputs:  state (ptu_state)  pan, tilt, speeds, moving, at_limit; at `rate` per second.
//                Camera sources read it as a `latest` input and stamp it into each frame's pose.
// Params:   backend (sim|serial, default sim)
//           world, scenario  sim back-end: the simulated world (see hw/device_params.hpp)
//           device (path), baud, timeout  serial back-end: the PTU-D46 port (docs/ptu-serial.md)
//           robot (path)  serial back-end: robot description with the axis limits
//           rate (Hz, default 20)
//           pan_limits, tilt_limits ([min, max] rad, default [] = the device's)  narrower
//                position limits; a command beyond them is clamped and reported
//           max_speed (rad/s, default 0 = the device's)  cap on velocity commands
//           tolerance (rad, default 0.005)  how close counts as "reached"
// Events:   ptu.reached {pan, tilt}  the last position command has completed
//           ptu.limit {axis, requested, limit}  a command asked beyond a limit (clamped), or
//                the device reported an axis-limit hit
//           ptu.connected / ptu.error / ptu.timeout / ptu.garbage  from the serial back-end
//                (docs/ptu-serial.md); the unit's own `!P`/`!T` arrive as ptu.limit {axis, device}
//
// A command is applied once, in the wave it arrives; relative commands are turned into absolute
// targets from the state at that moment, so every back-end sees checked, clamped targets.

#include <memory>
#include <optional>

#include "engine/node.hpp"
#include "engine/packet.hpp"
#include "hw/devices.hpp"

namespace fovea::hw {

class Ptu final : public Node {
 public:
  static constexpr In<PtuCmd> kCmd{0};
  static constexpr Out<PtuState> kState{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void activate() override;
  void process(Context& ctx) override;
  void safe_action(std::string_view reason) override;
  void finalize() override;
  double period() const override { return 1.0 / rate_; }

 private:
  struct Range {
    double min, max;
  };
  // Clamps one axis; a clamped value is reported as ptu.limit.
  double clamp_axis(Context& ctx, const char* axis, double requested, const Range& r);
  std::unique_ptr<PtuDevice> device_;
  Range pan_{}, tilt_{};
  double rate_ = 20, max_speed_ = 0, tolerance_ = 0.005;
  Packet last_cmd_;  // the last applied command (held, so its identity cannot be reused)
  std::optional<std::pair<double, double>> target_;  // awaiting ptu.reached
};

}  // namespace fovea::hw
