#include "hw/serial/ptu_axis.hpp"

#include <algorithm>
#include <cmath>

namespace fovea::hw::ptu {

namespace {
using Answer = PtuLink::Answer;
bool sent(const Answer& a) { return a.ok() || a.status == Answer::Status::refused; }
}  // namespace

void PtuAxis::set_resolution(double arcsec_per_step) {
  res = arcsec_per_step;
  min_steps = static_cast<long>(std::ceil(rad_to_steps(lim.min, res)));
  max_steps = static_cast<long>(std::floor(rad_to_steps(lim.max, res)));
  full_speed = std::max(1L, std::lround(rad_to_steps(lim.max_speed, res)));
  acc = std::max(1L, std::lround(rad_to_steps(lim.max_acc, res)));
}

bool PtuAxis::set_speed(PtuLink& link, long steps_per_s) {
  if (speed_setting == steps_per_s) return true;
  Answer r = link.ask(op('S'), steps_per_s);
  if (r.ok()) speed_setting = steps_per_s;
  return sent(r);
}

// The unit's answer to a new target. A refusal leaves its previous target standing.
bool PtuAxis::aim(const Answer& r, long new_target, bool at_speed) {
  if (!sent(r)) return false;
  if (r.ok()) {
    target = new_target;
    velocity = at_speed;
  }
  return true;
}

bool PtuAxis::move_to(PtuLink& link, double rad, bool relative) {
  long steps = std::clamp(std::lround(rad_to_steps(rad, res)), min_steps, max_steps);
  if (!set_speed(link, full_speed)) return false;
  bool at_rest = !velocity && !moving();
  Answer r = relative && at_rest ? link.ask(op('O'), steps - pos) : link.ask(op('P'), steps);
  return aim(r, steps, false);
}

bool PtuAxis::run_at(PtuLink& link, double rad_per_s) {
  long s = std::lround(std::abs(rad_to_steps(rad_per_s, res)));
  if (s < 1) return hold(link);
  if (!set_speed(link, s)) return false;
  if (speed_setting != s) return true;  // refused: reported, the axis keeps its last target
  long goal = rad_per_s > 0 ? max_steps : min_steps;
  return aim(link.ask(op('P'), goal), goal, true);
}

bool PtuAxis::hold(PtuLink& link) {
  Answer q = link.ask(op('P'), {}, PtuLink::Expect::number);
  if (!q.ok()) return sent(q);
  long p = std::lround(q.number);
  return aim(link.ask(op('P'), p), p, false);
}

bool PtuAxis::poll(PtuLink& link, double now) {
  Answer q = link.ask(op('P'), {}, PtuLink::Expect::number);
  if (!q.ok()) return sent(q);
  long p = std::lround(q.number);
  speed = now > pos_time ? rad(p - pos) / (now - pos_time) : 0;
  moved = p != pos;
  pos = p;
  pos_time = now;
  return true;
}

}  // namespace fovea::hw::ptu
