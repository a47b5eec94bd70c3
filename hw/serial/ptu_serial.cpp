#include "hw/serial/ptu_serial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <utility>

#include "engine/node.hpp"
#include "hw/serial/ptu_axis.hpp"
#include "hw/serial/ptu_link.hpp"

namespace fovea::hw {

namespace {

using ptu::PtuAxis;
using ptu::PtuLink;
using Answer = PtuLink::Answer;
using Expect = PtuLink::Expect;

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// What the engine asked of one axis, resolved when it asked (relative → absolute), so a newer
// request may replace an unsent one without losing an offset.
struct AxisGoal {
  enum class Kind { none, position, speed, hold };
  Kind kind = Kind::none;
  double value = 0;  // rad or rad/s
  bool relative = false;
};
struct Goals {
  AxisGoal pan, tilt;
};

// The engine's side of an axis (under the device mutex): the last target it asked for.
struct Commanded {
  double target = 0;
  bool from_position = false;  // after a speed command or a stop, relative moves start where it is
  bool at_limit = false;
};

void check_limits(const std::string& where, const PtuAxisLimits& l) {
  if (!(std::isfinite(l.min) && std::isfinite(l.max) && l.min < l.max))
    throw ConfigError(where + ": min must be below max");
  if (!(l.max_speed > 0 && l.max_acc > 0 && std::isfinite(l.max_speed) && std::isfinite(l.max_acc)))
    throw ConfigError(where + ": max_speed and max_acc must be positive");
}

void check_options(const SerialPtuOptions& o) {
  if (o.device.empty()) throw ConfigError("serial PTU: no device path given");
  std::string where = "serial PTU " + o.device;
  if (!(o.reply_timeout > 0 && o.reply_timeout <= 60))
    throw ConfigError(where + ": reply_timeout must be in (0, 60] s");
  if (!(o.poll_period > 0 && o.poll_period <= 10)) throw ConfigError(where + ": poll_period must be in (0, 10] s");
  check_limits(where + " pan limits", o.pan);
  check_limits(where + " tilt limits", o.tilt);
}

class SerialPtu final : public PtuDevice {
 public:
  explicit SerialPtu(const SerialPtuOptions& o) : opts_(o) {
    pan_.letter = 'P';
    pan_.lim = o.pan;
    tilt_.letter = 'T';
    tilt_.lim = o.tilt;
    link_ = std::make_unique<PtuLink>(o.device, o.baud, o.reply_timeout, [this](std::string name, json payload) {
      on_event(std::move(name), std::move(payload));
    });
    set_up();
    thread_ = std::thread([this] { run(); });
  }
  ~SerialPtu() override {
    link_->quit();
    thread_.join();
  }

  void command(const PtuCmd& cmd, double) override {
    {
      std::lock_guard lock(mu_);
      Goals g = pending_.value_or(Goals{});
      if (auto p = resolve(cmd.mode, cmd.pan, cmd_pan_, opts_.pan, state_.pan, "pan"); p.kind != AxisGoal::Kind::none)
        g.pan = p;
      if (auto t = resolve(cmd.mode, cmd.tilt, cmd_tilt_, opts_.tilt, state_.tilt, "tilt");
          t.kind != AxisGoal::Kind::none)
        g.tilt = t;
      pending_ = g;
    }
    link_->wake();
  }
  void stop(double) override {
    {
      std::lock_guard lock(mu_);
      pending_ = Goals{{AxisGoal::Kind::hold}, {AxisGoal::Kind::hold}};
      cmd_pan_ = {cmd_pan_.target, true, false};
      cmd_tilt_ = {cmd_tilt_.target, true, false};
    }
    link_->wake();
  }
  // The unit runs on real time: the state is the last poll's, whatever clock t is on.
  PtuState state(double) override {
    std::lock_guard lock(mu_);
    PtuState s = state_;
    s.at_limit = cmd_pan_.at_limit || cmd_tilt_.at_limit;
    return s;
  }
  PtuAxisLimits pan_limits() const override { return opts_.pan; }
  PtuAxisLimits tilt_limits() const override { return opts_.tilt; }
  std::vector<DeviceEvent> take_events() override {
    std::lock_guard lock(mu_);
    return std::exchange(events_, {});
  }

 private:
  void emit_locked(std::string name, json payload) {
    if (events_.size() >= kMaxPtuEvents) events_.erase(events_.begin());
    events_.push_back({std::move(name), std::move(payload)});
  }
  void on_event(std::string name, json payload) {
    std::lock_guard lock(mu_);
    if (name == "ptu.limit") (payload.value("axis", "") == "pan" ? cmd_pan_ : cmd_tilt_).at_limit = true;
    emit_locked(std::move(name), std::move(payload));
  }

  AxisGoal resolve(PtuCmd::Mode mode, double v, Commanded& c, const PtuAxisLimits& lim, double polled,
                   const char* axis) {
    if (!std::isfinite(v)) {
      emit_locked("ptu.error", {{"message", std::string("a command with a non-finite ") + axis + " value, ignored"},
                                {"device", opts_.device}});
      return {};
    }
    if (mode == PtuCmd::Mode::velocity) {
      c = {c.target, true, false};
      return {AxisGoal::Kind::speed, std::clamp(v, -lim.max_speed, lim.max_speed), false};
    }
    double want = mode == PtuCmd::Mode::relative ? (c.from_position ? polled : c.target) + v : v;
    double t = std::clamp(want, lim.min, lim.max);
    c = {t, false, t != want};
    return {AxisGoal::Kind::position, t, mode == PtuCmd::Mode::relative};
  }

  // Answers to set-up commands: anything but ok is a ConfigError naming the device.
  Answer need(Answer a, const std::string& what, const char* hint = "") {
    if (a.ok()) return a;
    if (a.status == Answer::Status::refused)
      throw ConfigError("the PTU on " + opts_.device + " refused `" + what + "`: ! " + a.text + hint);
    std::ostringstream msg;
    msg << "no reply from the PTU on " << opts_.device << " to `" << what << "` within " << opts_.reply_timeout
        << " s (check the cable, the baud rate (" << opts_.baud << ") and the unit's power)";
    throw ConfigError(msg.str());
  }

  void set_up() {
    if (opts_.disable_echo) need(link_->ask("ED", {}, Expect::ack, true), "ED");
    const char* feedback = opts_.terse ? "FT" : "FV";
    need(link_->ask(feedback, {}, Expect::ack, true), feedback);
    std::string firmware = need(link_->ask("V", {}, Expect::text, true), "V").text;
    link_->set_firmware(firmware);
    for (PtuAxis* a : {&pan_, &tilt_}) {
      std::string what = a->op('R');
      double res = need(link_->ask(what, {}, Expect::number, true), what).number;
      if (!(res > 0 && res < 36000))
        throw ConfigError("the PTU on " + opts_.device + " gave an impossible resolution to " + what + ": " +
                          std::to_string(res) + " arc seconds per step");
      a->set_resolution(res);
      const char* hint = "; lower the limits in the robot description or raise the unit's own";
      need(link_->ask(a->op('S'), a->full_speed, Expect::ack, true), a->op('S') + std::to_string(a->full_speed), hint);
      need(link_->ask(a->op('A'), a->acc, Expect::ack, true), a->op('A') + std::to_string(a->acc), hint);
      a->speed_setting = a->full_speed;
      long p = std::lround(need(link_->ask(a->op('P'), {}, Expect::number, true), a->op('P')).number);
      a->pos = a->target = p;
      a->pos_time = now_s();
    }
    std::lock_guard lock(mu_);
    cmd_pan_ = {pan_.rad(pan_.pos), false, false};
    cmd_tilt_ = {tilt_.rad(tilt_.pos), false, false};
    publish_locked();
    emit_locked("ptu.connected", {{"device", opts_.device},
                                  {"firmware", firmware},
                                  {"pan_resolution_arcsec", pan_.res},
                                  {"tilt_resolution_arcsec", tilt_.res}});
  }

  // After an outage the unit may have been power-cycled: set its modes and speeds again.
  void restore_unit() {
    if (opts_.disable_echo) link_->ask("ED");
    link_->ask(opts_.terse ? "FT" : "FV");
    for (PtuAxis* a : {&pan_, &tilt_}) {
      if (link_->ask(a->op('S'), a->full_speed).ok()) a->speed_setting = a->full_speed;
      link_->ask(a->op('A'), a->acc);
    }
  }

  void run() {
    std::optional<Goals> retry;  // goals cut short by an outage, sent again unless replaced
    double next_poll = 0;
    while (!link_->quitting()) {
      try {
        if (link_->in_outage()) {
          if (!link_->resync()) {
            link_->idle(opts_.poll_period);
            continue;
          }
          restore_unit();
          next_poll = 0;
          continue;
        }
        // Polls first when one is due, so a stream of commands cannot starve the state.
        double now = now_s();
        if (now >= next_poll) {
          next_poll = now + opts_.poll_period;
          if (pan_.poll(*link_, now) && tilt_.poll(*link_, now_s())) publish();
          continue;
        }
        std::optional<Goals> goals;
        {
          std::lock_guard lock(mu_);
          goals.swap(pending_);
        }
        if (!goals) goals.swap(retry);
        if (goals) {
          if (!execute(*goals)) retry = goals;
          publish();
          continue;
        }
        link_->idle(next_poll - now);
      } catch (const std::exception& e) {
        on_event("ptu.error", {{"message", e.what()}, {"device", opts_.device}});
        link_->idle(opts_.poll_period);
      }
    }
  }

  // False when the line failed under it (the goals are to be sent again after a resync).
  bool execute(const Goals& g) { return run_goal(pan_, g.pan) && run_goal(tilt_, g.tilt); }

  bool run_goal(PtuAxis& a, const AxisGoal& g) {
    switch (g.kind) {
      case AxisGoal::Kind::none: return true;
      case AxisGoal::Kind::hold: return a.hold(*link_);
      case AxisGoal::Kind::speed: return a.run_at(*link_, g.value);
      case AxisGoal::Kind::position: return a.move_to(*link_, g.value, g.relative);
    }
    return true;
  }

  void publish() {
    std::lock_guard lock(mu_);
    publish_locked();
  }
  void publish_locked() {
    state_.pan = pan_.rad(pan_.pos);
    state_.tilt = tilt_.rad(tilt_.pos);
    state_.pan_speed = pan_.moved ? pan_.speed : 0;
    state_.tilt_speed = tilt_.moved ? tilt_.speed : 0;
    state_.moving = pan_.moving() || tilt_.moving();
  }

  SerialPtuOptions opts_;
  PtuAxis pan_, tilt_;  // the I/O thread's (and set_up()'s, before it starts)
  std::mutex mu_;       // guards what follows
  std::optional<Goals> pending_;
  PtuState state_;
  Commanded cmd_pan_, cmd_tilt_;
  std::vector<DeviceEvent> events_;
  std::unique_ptr<PtuLink> link_;  // after what its event sink touches
  std::thread thread_;
};

}  // namespace

std::unique_ptr<PtuDevice> make_serial_ptu(const SerialPtuOptions& options) {
  check_options(options);
  return std::make_unique<SerialPtu>(options);
}

}  // namespace fovea::hw
