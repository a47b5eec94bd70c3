#pragma once
// One command, one reply, with a PTU-D46 on a serial line: the transaction layer under the
// `serial` PTU back-end. ask() sends a command and waits for its reply up to the reply timeout;
// what arrives on the way that is not that reply (an asynchronous `!P` / `!T`, garbage, a stale
// reply) goes to the event sink. A reply that does not come starts an outage: one `ptu.timeout`
// (or `ptu.error` for an I/O error), then silence until resync() finds the unit again.
// Used by one thread; only wake() and quit() may be called from others.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/packet.hpp"  // json
#include "hw/serial/ptu_protocol.hpp"
#include "hw/serial/serial_port.hpp"

namespace fovea::hw::ptu {

class PtuLink {
 public:
  using EventSink = std::function<void(std::string name, json payload)>;

  PtuLink(const std::string& device, int baud, double reply_timeout, EventSink sink);
  ~PtuLink();
  PtuLink(const PtuLink&) = delete;
  PtuLink& operator=(const PtuLink&) = delete;

  // What a reply must hold to be the one we wait for; anything else is reported and skipped.
  // The manual's kinds of reply tell a stale reply from ours: a command answers a bare `*`, a
  // query `* <result>`. ack: a bare `*`; number: a result with a number in it; text: a result
  // with a letter in it (`V`); firmware: the firmware string (resync()).
  enum class Expect { ack, number, text, firmware };
  struct Answer {
    enum class Status { ok, refused, no_reply, quit };
    Status status = Status::no_reply;
    std::string text;   // ok: the result; refused: the unit's message
    double number = 0;  // Expect::number
    bool ok() const { return status == Status::ok; }
  };
  // `op` with an optional argument, e.g. ask("PP", -500). A `!` reply is `refused` and becomes a
  // `ptu.error` event unless quiet (the set-up reports it as a ConfigError instead).
  Answer ask(std::string_view op, std::optional<long> arg = {}, Expect expect = Expect::ack, bool quiet = false);

  // The firmware string `V` answered at start-up: resync() waits for it to come back.
  void set_firmware(std::string firmware) { firmware_ = std::move(firmware); }
  bool in_outage() const { return outage_; }
  // Drops stale input and asks `V` until the firmware string answers. True when it did.
  bool resync();

  // Waits up to timeout_s for input (handled as unsolicited) or for wake().
  void idle(double timeout_s);
  void wake();
  void quit();
  bool quitting() const { return quit_.load(); }
  const std::string& path() const { return port_.path(); }

 private:
  bool satisfies(const ReplyItem& reply, Expect expect, Answer& answer);
  void read_into_items();
  void handle_unsolicited();
  void report(const ReplyItem& item);
  void lose_contact(const char* event, json payload);
  void clear_wake();

  serial::SerialPort port_;
  double reply_timeout_;
  EventSink sink_;
  ReplyParser parser_;
  std::vector<ReplyItem> items_;  // parsed, not handled yet
  std::string firmware_;
  bool outage_ = false;
  int wake_fd_ = -1;
  std::atomic<bool> quit_{false};
};

}  // namespace fovea::hw::ptu
