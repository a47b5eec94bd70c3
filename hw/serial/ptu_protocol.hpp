#pragma once
// The Directed Perception / FLIR PTU-D46 ASCII protocol (user's manual v2.14), as pure functions:
// command formatting and reply parsing, testable without a device. Facts used:
// * a command or query ends with a delimiter, a space or a carriage return; input is
//   case-insensitive;
// * success answers `*` (a command) or `* <result>` (a query), failure `! <message>`, each ended by
//   a CR; an axis-limit hit sends `!P` or `!T` asynchronously, so it can arrive between, or ahead
//   of, the replies we wait for;
// * `FV` (verbose) makes `PP` answer `* Current pan position is 0`, `FT` (terse) `* 0`;
// * with echo on (`EE`) the unit sends every command back before its reply;
// * `PR` / `TR` give the resolution in seconds of arc per position step (e.g. 185.1428).
// Anything else on the line (line noise, a reply with control bytes) is garbage.

#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fovea::hw::ptu {

// The back-end ends commands with a space: the manual's examples do, and an echo then shares the
// reply's line ("PP * 0").
inline constexpr char kDelimiter = ' ';

std::string format_command(std::string_view op);              // "PP" → "PP "
std::string format_command(std::string_view op, long value);  // "PP", -500 → "PP-500 "

struct ReplyItem {
  enum class Kind { ok, error, limit, garbage };
  Kind kind = Kind::garbage;
  std::string text;  // ok: the result after "* " (empty for a bare "*"); error: the message;
                     // garbage: the bytes as received
  char axis = 0;     // limit: 'P' or 'T'
  bool operator==(const ReplyItem&) const = default;
};

// Splits the bytes from a unit into replies. Feed it what the line delivers, in any pieces; an
// incomplete reply waits in the buffer for the rest.
class ReplyParser {
 public:
  // Longest reply kept waiting for its CR; past it the buffer is reported as garbage.
  static constexpr size_t kMaxReply = 512;

  // The command just sent (with or without its delimiter): if the unit echoes it, the echo is
  // skipped rather than reported as garbage. The last few commands are remembered.
  void expect_echo(std::string_view command);
  void feed(std::string_view bytes, std::vector<ReplyItem>& out);
  // Reports what is left in the buffer as garbage (nothing more is coming: a reply timed out).
  void flush(std::vector<ReplyItem>& out);
  // Forgets buffered input and expected echoes (a resynchronisation).
  void reset();
  size_t buffered() const { return buf_.size(); }

 private:
  bool take_echo(std::string_view chunk);
  std::string buf_;
  std::deque<std::string> echoes_;
};

// The first number in a query result: "0", "Current pan position is -500", "185.1428 seconds
// arc per Pan position". nullopt when there is none.
std::optional<double> first_number(std::string_view result);
// A position (whole steps) from a `PP` / `TP` result, terse or verbose.
std::optional<long> parse_steps(std::string_view result);

// Position steps ↔ radians with the unit's resolution in seconds of arc per step.
double steps_to_rad(double steps, double arcsec_per_step);
double rad_to_steps(double rad, double arcsec_per_step);  // not rounded

// Bytes as a printable ASCII string (\xNN for the rest), for events and messages.
std::string printable(std::string_view bytes);

}  // namespace fovea::hw::ptu
