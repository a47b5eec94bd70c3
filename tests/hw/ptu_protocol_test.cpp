// The PTU-D46 reply parser and command formatting, without a device: terse and verbose results,
// `!` errors, asynchronous `!P` / `!T` between and inside replies, echoed commands, garbage, and
// replies split across reads.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hw/serial/ptu_protocol.hpp"

namespace fovea::hw::ptu {
namespace {

using Kind = ReplyItem::Kind;

std::vector<ReplyItem> parse(std::string_view bytes, std::vector<std::string> sent = {}) {
  ReplyParser p;
  for (const auto& s : sent) p.expect_echo(s);
  std::vector<ReplyItem> out;
  p.feed(bytes, out);
  return out;
}

ReplyItem ok(std::string text) { return {Kind::ok, std::move(text), 0}; }
ReplyItem error(std::string text) { return {Kind::error, std::move(text), 0}; }
ReplyItem limit(char axis) { return {Kind::limit, {}, axis}; }
ReplyItem garbage(std::string bytes) { return {Kind::garbage, std::move(bytes), 0}; }

TEST(PtuProtocol, CommandsEndWithTheDelimiter) {
  EXPECT_EQ(format_command("PP"), "PP ");
  EXPECT_EQ(format_command("PP", -500), "PP-500 ");
  EXPECT_EQ(format_command("PO", 1500), "PO1500 ");
  EXPECT_EQ(format_command("V"), "V ");
}

TEST(PtuProtocol, TerseAndVerboseResults) {
  EXPECT_EQ(parse("*\r"), std::vector{ok("")});
  EXPECT_EQ(parse("* 0\r"), std::vector{ok("0")});
  EXPECT_EQ(parse("* Current pan position is -500\r"), std::vector{ok("Current pan position is -500")});
  EXPECT_EQ(parse("* 12\r\n* 13\r\n"), (std::vector{ok("12"), ok("13")}));  // CR LF line ends too
  EXPECT_EQ(parse_steps("0"), 0);
  EXPECT_EQ(parse_steps("Current pan position is -500"), -500);
  EXPECT_EQ(parse_steps("Current Tilt position is 23"), 23);
  EXPECT_DOUBLE_EQ(first_number("185.1428 seconds arc per Pan position").value(), 185.1428);
  EXPECT_DOUBLE_EQ(first_number("46.2857").value(), 46.2857);
}

TEST(PtuProtocol, ResultsWithoutANumberAreRejected) {
  EXPECT_FALSE(first_number("").has_value());
  EXPECT_FALSE(first_number("ASCII terse mode").has_value());
  EXPECT_FALSE(first_number("Pan-Tilt Controller v2.14.0(C14/E), (C)2006").has_value());
  EXPECT_FALSE(parse_steps("12.5").has_value());
  EXPECT_FALSE(parse_steps("Current pan position is").has_value());
  EXPECT_FALSE(first_number("nan").has_value());
}

TEST(PtuProtocol, ErrorReplies) {
  EXPECT_EQ(parse("! Illegal command\r"), std::vector{error("Illegal command")});
  EXPECT_EQ(parse("! Maximum allowable Pan position exceeded\r"),
            std::vector{error("Maximum allowable Pan position exceeded")});
}

TEST(PtuProtocol, AsyncLimitHitsInterleaveWithReplies) {
  EXPECT_EQ(parse("!P* 12\r!T"), (std::vector{limit('P'), ok("12"), limit('T')}));
  EXPECT_EQ(parse("!T! Illegal command\r"), (std::vector{limit('T'), error("Illegal command")}));
  // Split between the two bytes: nothing until the second one says which it is.
  ReplyParser p;
  std::vector<ReplyItem> out;
  p.feed("* 1\r!", out);
  EXPECT_EQ(out, std::vector{ok("1")});
  p.feed("P", out);
  EXPECT_EQ(out, (std::vector{ok("1"), limit('P')}));
  EXPECT_EQ(p.buffered(), 0u);
}

TEST(PtuProtocol, EchoedCommandsAreSkipped) {
  // Space delimiter: the echo shares the reply's line; CR delimiter: it has a line of its own.
  EXPECT_EQ(parse("PP * 22\r", {"PP "}), std::vector{ok("22")});
  EXPECT_EQ(parse("PP\r* 22\r", {"PP"}), std::vector{ok("22")});
  EXPECT_EQ(parse("pp-500 *\r", {"PP-500 "}), std::vector{ok("")});  // case-insensitive
  // Two commands in flight, echoed in order, and a limit hit between echo and reply.
  EXPECT_EQ(parse("PP500 *\rTP!T * 7\r", {"PP500 ", "TP "}), (std::vector{ok(""), limit('T'), ok("7")}));
  // The same text without a command sent is not an echo.
  EXPECT_EQ(parse("PP * 22\r"), (std::vector{garbage("PP "), ok("22")}));
}

TEST(PtuProtocol, GarbageIsReportedAndTheReplyAfterItKept) {
  EXPECT_EQ(parse("\x01\xffzz* 0\r"), (std::vector{garbage("\x01\xffzz"), ok("0")}));
  EXPECT_EQ(parse("noise\r* 3\r"), (std::vector{garbage("noise"), ok("3")}));
  // Control bytes inside a reply make the whole line garbage.
  EXPECT_EQ(parse("* 0\x01\x02\r"), std::vector{garbage("* 0\x01\x02")});
  // A line that never ends is reported once it is longer than any reply.
  std::vector<ReplyItem> out = parse(std::string(ReplyParser::kMaxReply + 10, 'z'));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].kind, Kind::garbage);
}

TEST(PtuProtocol, IncompleteRepliesWaitForTheirEndAndFlushAsGarbage) {
  ReplyParser p;
  std::vector<ReplyItem> out;
  std::string verbose = "* Current pan position is 1234\r";
  for (char c : verbose) p.feed(std::string_view(&c, 1), out);  // one byte per read
  EXPECT_EQ(out, std::vector{ok("Current pan position is 1234")});
  out.clear();
  p.feed("* 12", out);
  EXPECT_TRUE(out.empty());
  p.flush(out);
  EXPECT_EQ(out, std::vector{garbage("* 12")});
  EXPECT_EQ(p.buffered(), 0u);
}

TEST(PtuProtocol, StepsAndRadiansWithTheUnitsResolution) {
  // 185.1428 arc seconds per step is 0.0514285° (the manual's example).
  EXPECT_NEAR(steps_to_rad(1, 185.1428) * 180 / std::numbers::pi, 0.0514285, 1e-7);
  EXPECT_DOUBLE_EQ(steps_to_rad(1, 3600), std::numbers::pi / 180);  // 3600" = 1°
  EXPECT_NEAR(steps_to_rad(-500, 46.2857), -500 * 46.2857 / 3600 * std::numbers::pi / 180, 1e-12);
  for (double steps : {-3090.0, -1.0, 0.0, 7.0, 3090.0})
    EXPECT_NEAR(rad_to_steps(steps_to_rad(steps, 185.1428), 185.1428), steps, 1e-9);
  // 21.3° is 414 steps, as the manual works out.
  EXPECT_EQ(std::lround(rad_to_steps(21.3 * std::numbers::pi / 180, 185.1428)), 414);
}

TEST(PtuProtocol, PrintableEscapesControlBytes) {
  EXPECT_EQ(printable("\x01\xffzz"), "\\x01\\xffzz");
  EXPECT_EQ(printable("* 0"), "* 0");
  EXPECT_EQ(printable("a\\b"), "a\\x5cb");
}

}  // namespace
}  // namespace fovea::hw::ptu
