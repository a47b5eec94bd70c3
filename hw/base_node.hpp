#pragma once
// hw.base — the mobile base (differential drive, DESIGN §11).
//
// Inputs:   cmd (twist, latest, optional)  v (m/s), w (rad/s); a command deadline of 0.5 s with
//                *stop* as its safe action: no fresh command in time → the base brakes to a stop
// Outputs:  odom (base_pose)  odometry pose and speeds, at `rate` per second
// Params:   backend (sim, default sim); world, scenario  sim back-end (hw/device_params.hpp)
//           rate (Hz, default 20)
//           max_v, max_w, max_acc, max_alpha (0 = the robot's limits)  caps enforced on every
//                command whatever it asks: speeds clamped, changes ramped at the accelerations
//           stall_time (s, default 1)  commanded to move but the odometry stands still that long
//           journal (path, default "")  append every command sent to the device as a JSON line
//                {"t", "v", "w", "why"}; a crash of the process appends a stop line too
//                (hw/crash_stop.hpp), so the last line says what the base was last told
// Events:   base.stalled {v, w, since}  once per stall; the command is kept (the planner decides)
//
// The command is re-sent every wave while it ramps, so the caps hold even for a device that would
// jump to a setpoint at once.

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "engine/node.hpp"
#include "engine/packet.hpp"
#include "hw/crash_stop.hpp"
#include "hw/devices.hpp"

namespace fovea::hw {

class Base final : public Node {
 public:
  static constexpr In<Twist> kCmd{0};
  static constexpr Out<BasePose> kOdom{0};
  static NodeSpec spec();

  Base() = default;
  ~Base() override;
  void configure(const Params& p) override;
  void activate() override;
  void process(Context& ctx) override;
  void safe_action(std::string_view reason) override;
  void finalize() override;
  double period() const override { return 1.0 / rate_; }

 private:
  void send(const Twist& out, double t);
  // One JSON line of the command journal (when there is one): what the device was told, and why.
  void journal(double t, const Twist& told, const char* why);
  void close_journal();
  std::unique_ptr<BaseDevice> device_;
  BaseLimits caps_;
  double rate_ = 20, stall_time_ = 1;
  Twist want_;                 // the latest command, capped
  Twist sent_;                 // what the device was last told
  double last_t_ = -1;         // time of the last ramp step
  Packet last_cmd_;            // the last applied command packet
  std::optional<BasePose> still_pose_;  // where the base stood when it last made no progress
  double still_since_ = 0;
  bool stalled_ = false;
  std::FILE* journal_ = nullptr;
  CrashStop crash_stop_;
};

}  // namespace fovea::hw
