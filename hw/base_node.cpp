#include "hw/base_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "hw/device_params.hpp"
#include "hw/sim/sim_devices.hpp"

namespace fovea::hw {

namespace {

double toward(double cur, double want, double step) {
  return want > cur ? std::min(want, cur + step) : std::max(want, cur - step);
}

// A cap from a parameter: 0 = the device's; above the device's is refused (a cap never raises a limit).
double cap(const Params& p, const char* name, double device) {
  double v = p.get<double>(name);
  if (v == 0) return device;
  if (v > device + 1e-12)
    throw ConfigError(std::string(name) + " = " + std::to_string(v) + " exceeds the robot's limit " +
                      std::to_string(device));
  return v;
}

}  // namespace

NodeSpec Base::spec() {
  SpecBuilder b("hw.base", "differential-drive mobile base: v/w commands in, odometry out, speed caps enforced");
  b.source(SourceKind::live)
      .input(kCmd, "cmd", InputMode::latest, "velocity command (v m/s, w rad/s)", true)
      .deadline(0.5, "stop")
      .output(kOdom, "odom", "odometry pose and speeds")
      .resource("base:${backend}:${world}")
      .choice("backend", "sim", {"sim"}, "device back-end: sim (the simulated robot)");
  sim_backend_params(b);
  return b.number("rate", 20, 0.1, 1000, "odometry messages (and command ramp steps) per second")
      .number("max_v", 0, 0, 10, "speed cap (m/s); 0 = the robot's limit")
      .number("max_w", 0, 0, 20, "turn-rate cap (rad/s); 0 = the robot's limit")
      .number("max_acc", 0, 0, 20, "acceleration cap (m/s²); 0 = the robot's limit")
      .number("max_alpha", 0, 0, 50, "angular acceleration cap (rad/s²); 0 = the robot's limit")
      .number("stall_time", 1, 0.05, 60, "seconds of no progress while commanded to move before base.stalled")
      .path("journal", "", "append every device command as a JSON line (and a stop line on a crash)")
      .event("base.stalled", {"v", "w", "since"}, "commanded to move, the odometry stood still for stall_time");
}

Base::~Base() { close_journal(); }

void Base::configure(const Params& p) {
  close_journal();
  device_ = sim::make_sim_base(sim_world(p));
  BaseLimits dev = device_->limits();
  caps_ = {cap(p, "max_v", dev.max_v), cap(p, "max_w", dev.max_w), cap(p, "max_acc", dev.max_acc),
           cap(p, "max_alpha", dev.max_alpha)};
  rate_ = p.get<double>("rate");
  stall_time_ = p.get<double>("stall_time");
  if (auto path = p.get<std::string>("journal"); !path.empty()) {
    journal_ = std::fopen(path.c_str(), "a");
    if (!journal_) throw ConfigError("journal " + path + ": " + std::strerror(errno));
    std::setvbuf(journal_, nullptr, _IOLBF, 0);
    crash_stop_ = CrashStop(fileno(journal_), "{\"t\":null,\"v\":0,\"w\":0,\"why\":\"crash\"}\n");
  }
  want_ = sent_ = {};
  last_t_ = -1;
}

void Base::activate() {
  last_cmd_ = {};
  want_ = {};
  still_pose_.reset();
  stalled_ = false;
}

void Base::send(const Twist& out, double t) {
  device_->command(out, t);
  if (out.v != sent_.v || out.w != sent_.w) journal(t, out, "cmd");  // a re-sent command is no news
  sent_ = out;
}

void Base::journal(double t, const Twist& told, const char* why) {
  if (journal_)
    std::fprintf(journal_, "{\"t\":%.6f,\"v\":%.6g,\"w\":%.6g,\"why\":\"%s\"}\n", t, told.v, told.w, why);
}

void Base::process(Context& ctx) {
  const double t = ctx.wave().stamp;
  const Packet& pkt = ctx.packet(kCmd.index);
  const bool fresh = pkt && pkt.identity() != last_cmd_.identity();
  if (fresh) {
    last_cmd_ = pkt;
    const Twist& c = *ctx.in(kCmd);
    want_ = {std::isfinite(c.v) ? std::clamp(c.v, -caps_.max_v, caps_.max_v) : 0.0,
             std::isfinite(c.w) ? std::clamp(c.w, -caps_.max_w, caps_.max_w) : 0.0};
  }
  // Ramp from what the device was last told: the caps hold whatever the commands do.
  double dt = last_t_ < 0 ? 1.0 / rate_ : std::max(0.0, t - last_t_);
  last_t_ = t;
  Twist out{toward(sent_.v, want_.v, caps_.max_acc * dt), toward(sent_.w, want_.w, caps_.max_alpha * dt)};
  if (fresh || out.v != sent_.v || out.w != sent_.w) send(out, t);

  BasePose odom = device_->odometry(t);
  const bool commanded = std::abs(sent_.v) > 0.02 || std::abs(sent_.w) > 0.05;
  const bool progressed = still_pose_ && (std::hypot(odom.x - still_pose_->x, odom.y - still_pose_->y) > 0.01 ||
                                          std::abs(odom.heading - still_pose_->heading) > 0.02);
  if (!commanded || !still_pose_ || progressed) {
    still_pose_ = odom;
    still_since_ = t;
    stalled_ = false;
  } else if (!stalled_ && t - still_since_ >= stall_time_) {
    stalled_ = true;
    ctx.emit("base.stalled", {{"v", sent_.v}, {"w", sent_.w}, {"since", still_since_}});
  }
  emit_all(ctx, device_->take_events());
  ctx.out(kOdom, odom);
}

void Base::safe_action(std::string_view reason) {
  // Stop: the device brakes under its own deceleration limits; the ramp starts again from zero.
  double t = env().clock->now();
  want_ = {};
  device_->stop(t);
  // `reason` is "estop" or the name of the input whose deadline passed.
  journal(t, {}, reason == "estop" ? "estop" : "deadline");
  sent_ = {};  // (last_cmd_ stays: the stale command in the latest slot must not restart the base)
}

void Base::finalize() {
  if (device_) {
    double t = env().clock->now();
    device_->stop(t);
    journal(t, {}, "shutdown");
  }
  close_journal();
  device_.reset();
}

void Base::close_journal() {
  crash_stop_ = CrashStop();
  if (journal_) std::fclose(journal_);
  journal_ = nullptr;
}

}  // namespace fovea::hw
