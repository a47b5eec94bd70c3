#pragma once
// The `serial` back-end of hw::PtuDevice: a Directed Perception / FLIR PTU-D46 on a serial line,
// ASCII protocol (hw/serial/ptu_protocol.hpp, docs/ptu-serial.md).
//
// Opening configures the unit and throws ConfigError naming the device when it cannot: `ED`
// (unless echo is kept; echoes are skipped either way), `FT` or `FV`, `V` (the firmware, reported
// in a `ptu.connected` event), `PR` / `TR` (resolutions), `PS` / `TS` / `PA` / `TA` from the
// limits, and a first `PP` / `TP`.
//
// Then a private I/O thread owns the line. command() and stop() only leave a request for it and
// return at once; a newer request replaces one not yet sent. The thread sends it and polls `PP` /
// `TP` every poll period, which keeps state() fresh; state() returns that cached state.
// * absolute: `PP` / `TP` of the target clamped to the limits (`at_limit` when clamped);
// * relative: from the last target, clamped; sent as `PO` / `TO` when the axis rests on its last
//   target (the manual's offset is from the current position, the engine's from the last target:
//   the two agree then), as `PP` / `TP` of the new target otherwise;
// * velocity: per axis, `PS` / `TS` of the speed and `PP` / `TP` of the limit in its direction;
//   a speed under one step per second holds the axis; position commands restore the full speed;
// * stop(): hold, i.e. query `PP` / `TP` and command those positions (the unit brakes under its
//   acceleration limit and comes back to where it was when asked).
// Events (take_events(), oldest first, at most kMaxEvents kept): `ptu.error` for a `!` reply or
// an I/O error, `ptu.limit` for an asynchronous `!P` / `!T`, `ptu.garbage` for bytes that are
// not a reply or a reply that does not fit the query, `ptu.timeout` for a reply that did not come
// within the reply timeout (once per outage). After a timeout the thread resynchronises: it drops
// stale input and sends `V` until the firmware string comes back, then carries on with the latest
// request. The destructor wakes the thread and joins it at once, whatever the line is doing.

#include <memory>
#include <string>

#include "hw/devices.hpp"

namespace fovea::hw {

struct SerialPtuOptions {
  std::string device;          // e.g. /dev/ttyUSB0
  int baud = 9600;             // the unit's factory setting
  double reply_timeout = 0.5;  // s to wait for a reply
  double poll_period = 0.05;   // s between position polls
  PtuAxisLimits pan, tilt;     // rad, rad/s, rad/s² (the robot description's)
  bool disable_echo = true;    // send `ED` at start-up; false: leave echo as it is
  bool terse = true;           // `FT` at start-up; false: `FV` (verbose replies are parsed too)
};

inline constexpr size_t kMaxPtuEvents = 256;

// Throws ConfigError (bad options, device that cannot be opened, unit that does not answer the
// set-up or refuses it), naming the device.
std::unique_ptr<PtuDevice> make_serial_ptu(const SerialPtuOptions& options);

}  // namespace fovea::hw
