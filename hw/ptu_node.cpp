#include "hw/ptu_node.hpp"

#include <cmath>

#include "hw/device_params.hpp"
#include "robot/robot_description.hpp"
#include "hw/serial/ptu_serial.hpp"
#include "hw/sim/sim_devices.hpp"

namespace fovea::hw {

namespace {

// [min, max] from a parameter, inside the device's range; [] = the device's range.
std::pair<double, double> range_param(const Params& p, const char* name, const PtuAxisLimits& dev) {
  const json& v = p.at(name);
  if (v.is_array() && v.empty()) return {dev.min, dev.max};
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    throw ConfigError(std::string(name) + ": expected [min, max] in radians or [] for the device's range, got " +
                      v.dump());
  double lo = v[0].get<double>(), hi = v[1].get<double>();
  if (!(lo < hi)) throw ConfigError(std::string(name) + ": min must be below max, got " + v.dump());
  if (lo < dev.min - 1e-9 || hi > dev.max + 1e-9)
    throw ConfigError(std::string(name) + ": " + v.dump() + " reaches beyond the device's range [" +
                      std::to_string(dev.min) + ", " + std::to_string(dev.max) + "]");
  return {lo, hi};
}

}  // namespace

NodeSpec Ptu::spec() {
  SpecBuilder b("hw.ptu", "pan-tilt unit: pan/tilt commands in, its state out at its own rate");
  b.source(SourceKind::live)
      .input(kCmd, "cmd", InputMode::latest, "absolute, relative or velocity pan/tilt command", true)
      .deadline(0.5, "hold")
      .output(kState, "state", "pan, tilt, speeds, moving, at_limit")
      .resource("ptu:${backend}:${device}")
      .choice("backend", "sim", {"sim", "serial"},
              "device back-end: sim (the simulated robot) or serial (a PTU-D46 on a serial line)");
  sim_backend_params(b);
  return b.text("device", "", "serial back-end: the PTU's serial port, e.g. /dev/ttyUSB0")
      .integer("baud", 9600, 1200, 115200, "serial back-end: line speed (the unit's factory setting is 9600)")
      .number("timeout", 0.5, 0.01, 10, "serial back-end: seconds to wait for a reply before ptu.timeout")
      .path("robot", "", "serial back-end: robot description with the PTU's axis limits (graphs/robots/*.json)")
      .number("rate", 20, 0.1, 1000, "state messages per second")
      .param({"pan_limits", ParamType::any_json, json::array(), {}, {}, {},
              "[min, max] pan (rad) inside the device's range; [] = the device's range"})
      .param({"tilt_limits", ParamType::any_json, json::array(), {}, {}, {},
              "[min, max] tilt (rad) inside the device's range; [] = the device's range"})
      .number("max_speed", 0, 0, 100, "cap on velocity commands (rad/s); 0 = the device's speed limits")
      .number("tolerance", 0.005, 1e-6, 1, "how close to the target counts as reached (rad)")
      .event("ptu.reached", {"pan", "tilt"}, "the last position command has completed")
      .event("ptu.limit", {"axis", "requested", "limit"},
             "a command asked beyond a position limit (clamped); from the serial unit's own `!P`/`!T`: {axis, device}")
      .event("ptu.connected", {"device", "firmware", "pan_resolution_arcsec", "tilt_resolution_arcsec"},
             "serial back-end: the unit answered the set-up")
      .event("ptu.error", {"device", "command", "message"}, "serial back-end: the unit refused a command (`!`)")
      .event("ptu.timeout", {"device", "command", "timeout"}, "serial back-end: no reply in time (once per outage)")
      .event("ptu.garbage", {"device", "bytes", "length", "reason"}, "serial back-end: bytes that are no reply");
}

namespace {

std::unique_ptr<PtuDevice> make_device(const Params& p, double rate) {
  if (p.get<std::string>("backend") == "sim") return sim::make_sim_ptu(sim_world(p));
  SerialPtuOptions o;
  o.device = p.get<std::string>("device");
  if (o.device.empty()) throw ConfigError("backend serial needs `device`, the PTU's serial port (e.g. /dev/ttyUSB0)");
  auto robot_file = p.get<std::string>("robot");
  if (robot_file.empty())
    throw ConfigError("backend serial needs `robot`, a robot description with the PTU's limits (graphs/robots/b21.json)");
  RobotDescription robot;
  if (Diagnostics d = load_robot_description(robot_file, robot); !d.empty()) {
    std::string msg = "robot description " + robot_file + " has errors:";
    for (const auto& e : d) msg += "\n  " + format(e);
    throw ConfigError(msg);
  }
  o.baud = p.get<int>("baud");
  o.reply_timeout = p.get<double>("timeout");
  o.poll_period = std::min(0.05, 1.0 / rate);  // a state message never repeats a stale poll
  o.pan = robot.pan;
  o.tilt = robot.tilt;
  return make_serial_ptu(o);
}

}  // namespace

void Ptu::configure(const Params& p) {
  rate_ = p.get<double>("rate");
  device_ = make_device(p, rate_);
  auto [pl, ph] = range_param(p, "pan_limits", device_->pan_limits());
  auto [tl, th] = range_param(p, "tilt_limits", device_->tilt_limits());
  pan_ = {pl, ph};
  tilt_ = {tl, th};
  max_speed_ = p.get<double>("max_speed");
  tolerance_ = p.get<double>("tolerance");
  last_cmd_ = {};
  target_.reset();
}

void Ptu::activate() { last_cmd_ = {}; }

double Ptu::clamp_axis(Context& ctx, const char* axis, double requested, const Range& r) {
  double v = std::clamp(requested, r.min, r.max);
  if (v != requested)
    ctx.emit("ptu.limit", {{"axis", axis}, {"requested", requested}, {"limit", v}});
  return v;
}

void Ptu::process(Context& ctx) {
  const double t = ctx.wave().stamp;
  const Packet& pkt = ctx.packet(kCmd.index);
  if (pkt && pkt.identity() != last_cmd_.identity()) {
    last_cmd_ = pkt;
    PtuCmd c = *ctx.in(kCmd);
    if (c.mode == PtuCmd::Mode::velocity) {
      double cap_p = max_speed_ > 0 ? max_speed_ : device_->pan_limits().max_speed;
      double cap_t = max_speed_ > 0 ? max_speed_ : device_->tilt_limits().max_speed;
      c.pan = std::clamp(c.pan, -cap_p, cap_p);
      c.tilt = std::clamp(c.tilt, -cap_t, cap_t);
      target_.reset();
    } else {
      if (c.mode == PtuCmd::Mode::relative) {
        // From the state now: every back-end then gets the same checked absolute target.
        PtuState s = device_->state(t);
        c.pan += target_ ? target_->first : s.pan;
        c.tilt += target_ ? target_->second : s.tilt;
        c.mode = PtuCmd::Mode::absolute;
      }
      c.pan = clamp_axis(ctx, "pan", c.pan, pan_);
      c.tilt = clamp_axis(ctx, "tilt", c.tilt, tilt_);
      target_ = {c.pan, c.tilt};
    }
    device_->command(c, t);
  }
  PtuState s = device_->state(t);
  if (target_ && !s.moving && std::abs(s.pan - target_->first) <= tolerance_ &&
      std::abs(s.tilt - target_->second) <= tolerance_) {
    ctx.emit("ptu.reached", {{"pan", s.pan}, {"tilt", s.tilt}});
    target_.reset();
  }
  emit_all(ctx, device_->take_events());
  ctx.out(kState, s);
}

void Ptu::safe_action(std::string_view) {
  // Hold: velocity commands stop; a position move stops where it is.
  device_->stop(env().clock->now());
  target_.reset();
}

void Ptu::finalize() {
  if (device_) device_->stop(env().clock->now());
  device_.reset();
}

}  // namespace fovea::hw
