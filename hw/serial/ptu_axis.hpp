#pragma once
// One axis of a PTU-D46 as the `serial` back-end's I/O thread sees it, in the unit's steps, and
// the commands that move it (docs/ptu-serial.md). Pan and tilt differ only in the first letter of
// their commands (PP / TP, PO / TO, PS / TS, PA / TA, PR / TR) and in their resolution.
//
// Each action returns false when the line failed under it (no reply, or quitting): it is to be
// done again after a resynchronisation. A refusal (`!`) is reported by the link as `ptu.error`
// and counts as done; the unit's previous target stands.

#include <string>

#include "robot/robot_description.hpp"
#include "hw/serial/ptu_link.hpp"

namespace fovea::hw::ptu {

struct PtuAxis {
  char letter = 'P';
  PtuAxisLimits lim;
  double res = 0;                                              // seconds of arc per step (PR / TR)
  long min_steps = 0, max_steps = 0, full_speed = 0, acc = 0;  // from lim and res
  long pos = 0;                                                // last polled position
  double pos_time = -1, speed = 0;                             // s (steady clock), rad/s
  bool moved = false;                                          // the last poll found it somewhere else
  long target = 0;                                             // the last target the unit accepted
  long speed_setting = 0;                                      // the last PS / TS it accepted
  bool velocity = false;                                       // target is a limit reached at a commanded speed

  std::string op(char c) const { return {letter, c}; }
  double rad(long steps) const { return steps_to_rad(static_cast<double>(steps), res); }
  // The resolution, and what follows from it: limits, full speed and acceleration in steps.
  void set_resolution(double arcsec_per_step);
  bool moving() const { return moved || pos != target; }

  // Absolute target (rad, within the limits). `relative` asks for PO / TO when the axis rests
  // on its last target: the unit's offset is from where it is, the engine's from the last target.
  bool move_to(PtuLink& link, double rad, bool relative);
  // Velocity from position commands: the speed, then the limit in its direction as target;
  // under one step per second, hold.
  bool run_at(PtuLink& link, double rad_per_s);
  // Where the axis is now becomes its target.
  bool hold(PtuLink& link);
  // PP / TP: position, speed estimate, moved.
  bool poll(PtuLink& link, double now);

 private:
  bool set_speed(PtuLink& link, long steps_per_s);
  bool aim(const PtuLink::Answer& answer, long new_target, bool at_speed);
};

}  // namespace fovea::hw::ptu
