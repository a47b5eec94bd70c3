#pragma once
// A simulated Directed Perception PTU-D46 on a pseudo-terminal, for tests of the `serial` PTU
// back-end and of the hw.ptu node. Written as the unit's firmware, from the protocol facts in
// issue 5 (user's manual v2.14); it shares no code with the back-end.
//
// Open path() as a serial device. The unit's own thread reads commands, answers them and moves
// both axes in real time under their speed and acceleration settings:
// * a command or query ends with a space, CR or LF; input is case-insensitive;
// * `*` + eol answers a command, `* <result>` + eol a query, `! <message>` + eol a failure;
// * PP/TP query or set the absolute position (a target beyond the position limits is refused
//   with `!`), PO/TO query the target or move by an offset from the current position;
//   PS/TS, PA/TA query or set speed (steps/s) and acceleration (steps/s²); PR/TR give the
//   resolution (arc seconds per step); `A` answers only once both axes have reached their
//   targets, and reads no further command until then;
// * FV/FT select verbose (`* Current pan position is 0`) or terse (`* 0`) results, F queries it;
//   EE/ED enable or disable the echo of every byte received, E queries it; V gives the version.
// Faults for tests: an asynchronous `!P` / `!T` (sent as is, without eol, between replies),
// garbage bytes, a mute unit (executes, sends nothing), a refusal of the next command, a delay on
// everything it sends.
//
//   PtyPtu dev({.verbose = false});
//   auto ptu = make_serial_ptu({.device = dev.path(), ...});
//   dev.inject_async_limit('P');
//   ASSERT_TRUE(dev.wait_until([&] { return dev.pan_steps() == 500; }));

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace fovea::testing {

struct PtyPtuOptions {
  double pan_resolution = 185.1428;      // arc seconds per step (PR)
  double tilt_resolution = 46.2857;      // (TR)
  long pan_min = -3090, pan_max = 3090;  // position limits (steps)
  long tilt_min = -3600, tilt_max = 2400;
  long pan_start = 0, tilt_start = 0;
  long speed = 2000, acc = 20000;                 // power-up PS/TS (steps/s) and PA/TA (steps/s²)
  long max_speed = 500'000, max_acc = 5'000'000;  // highest settings the unit accepts
  bool verbose = true;                            // power-up feedback: FV (true) or FT
  bool echo = false;                              // power-up echo: EE (true) or ED
  // Raw mode on the line at creation. false keeps the pseudo-terminal's cooked defaults (echo,
  // line editing, CR→NL), as an unknown serial port would have them: the host must set raw mode.
  bool raw = true;
  std::string eol = "\r";  // what ends a reply
  std::string version = "Pan-Tilt Controller v2.14.0(C14/E), (C)2006 Directed Perception, Inc., All Rights Reserved";
};

class PtyPtu {
 public:
  explicit PtyPtu(PtyPtuOptions options = {});
  ~PtyPtu();
  PtyPtu(const PtyPtu&) = delete;
  PtyPtu& operator=(const PtyPtu&) = delete;

  const std::string& path() const;  // the pseudo-terminal's slave side
  const PtyPtuOptions& options() const;

  // Where the axes are now and where they are going (steps), the settings, the modes.
  long pan_steps() const;
  long tilt_steps() const;
  long pan_target() const;
  long tilt_target() const;
  long pan_speed() const;  // PS setting
  long tilt_speed() const;
  long pan_acc() const;
  long tilt_acc() const;
  bool verbose() const;
  bool echo() const;
  bool moving() const;
  // Every command and query received, upper-cased, oldest first.
  std::vector<std::string> commands() const;
  size_t command_count() const;

  // Faults.
  void inject_async_limit(char axis);  // 'P' or 'T'
  void inject_garbage(std::string bytes);
  void set_mute(bool mute);              // executes commands, sends nothing
  void fail_next(std::string message);   // the next command is not executed: `! <message>`
  void set_reply_delay(double seconds);  // everything sent from now leaves this much later

  // Waits until pred() holds, checking it again whenever the unit has done something (read,
  // answered, moved). False when the timeout passes first: a guard against hanging, not a clock.
  bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout = std::chrono::seconds(5)) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fovea::testing
