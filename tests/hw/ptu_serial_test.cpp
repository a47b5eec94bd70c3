// The `serial` PTU back-end against the simulated PTU-D46 on a pseudo-terminal: set-up, absolute,
// relative and velocity moves, stop, limits, verbose/terse and echo modes, and every fault the
// unit can show (`!` errors, `!P` / `!T`, garbage, silence, late replies) as events, without a
// hang. Waits are PtyPtu::wait_until, re-checked whenever the unit acts (the back-end polls it).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <future>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/node.hpp"
#include "hw/serial/ptu_serial.hpp"
#include "hw/serial/serial_port.hpp"
#include "tests/hw/ptu_pty_device.hpp"

namespace fovea::testing {
namespace {

using hw::DeviceEvent;
using hw::PtuDevice;

double rad_per_step(double arcsec) { return arcsec / 3600 * std::numbers::pi / 180; }
long steps_for(double rad, double arcsec) { return std::lround(rad / rad_per_step(arcsec)); }

// Fast axes so a move takes about 0.1 s; inside the unit's limits (±2.77 rad pan, −0.81…0.54 tilt).
// The unit answers at once: a reply timeout of a second is only ever reached on purpose, even on
// a loaded machine under a sanitizer.
hw::SerialPtuOptions options_for(const PtyPtu& dev, double reply_timeout = 1.0) {
  hw::SerialPtuOptions o;
  o.device = dev.path();
  o.baud = 115200;
  o.reply_timeout = reply_timeout;
  o.poll_period = 0.02;
  o.pan = {-2.5, 2.5, 10, 200};
  o.tilt = {-0.7, 0.5, 10, 200};
  return o;
}

// Every event the back-end has reported so far.
struct EventLog {
  explicit EventLog(PtuDevice& p) : ptu(p) {}
  PtuDevice& ptu;
  std::vector<DeviceEvent> seen;
  std::optional<DeviceEvent> find(const std::string& name) {
    for (auto& e : ptu.take_events()) seen.push_back(std::move(e));
    for (const auto& e : seen)
      if (e.name == name) return e;
    return std::nullopt;
  }
  size_t count(const std::string& name) {
    find(name);
    size_t n = 0;
    for (const auto& e : seen) n += e.name == name;
    return n;
  }
};

// The back-end's state shows both axes at rest on these unit positions.
bool rests_at(PtuDevice& ptu, const PtyPtu& dev, long pan, long tilt) {
  PtuState s = ptu.state(0);
  double p = rad_per_step(dev.options().pan_resolution), t = rad_per_step(dev.options().tilt_resolution);
  return !s.moving && std::abs(s.pan - static_cast<double>(pan) * p) < p / 2 &&
         std::abs(s.tilt - static_cast<double>(tilt) * t) < t / 2;
}

// ---- the simulated unit itself, spoken to by hand ----

std::string exchange(hw::serial::SerialPort& port, const std::string& bytes, size_t replies) {
  port.write_all(bytes, 1);
  std::string got;
  while (static_cast<size_t>(std::count(got.begin(), got.end(), '\r')) < replies) {
    if (port.wait(5) == hw::serial::SerialPort::Wait::timeout) break;  // failure guard
    got += port.read_available();
  }
  return got;
}

TEST(PtyPtu, AnswersVerboseAndTerseQueriesAndRefusesPositionsBeyondItsLimits) {
  PtyPtu dev;
  hw::serial::SerialPort port(dev.path(), 9600);
  EXPECT_EQ(exchange(port, "PP ", 1), "* Current pan position is 0\r");
  EXPECT_EQ(exchange(port, "ft\rpp\rTR ", 3), "*\r* 0\r* 46.2857\r");  // CR delimiters, lower case
  EXPECT_EQ(exchange(port, "V ", 1), "* " + dev.options().version + "\r");
  EXPECT_EQ(exchange(port, "PP4000 ", 1), "! Maximum allowable Pan position exceeded\r");
  EXPECT_EQ(exchange(port, "EE PP ", 2), "*\rPP * 0\r");  // echo from the next command on
}

TEST(PtyPtu, AWaitsUntilTheLastPositionCommandHasCompleted) {
  PtyPtu dev({.verbose = false});
  hw::serial::SerialPort port(dev.path(), 9600);
  // 300 steps at 2000 steps/s take over 0.15 s: a PP answered without waiting would not say 300.
  EXPECT_EQ(exchange(port, "PP300 A PP ", 3), "*\r*\r* 300\r");
}

// ---- the back-end ----

TEST(SerialPtu, OpeningSetsUpTheUnit) {
  PtyPtu dev({.verbose = true, .echo = true});
  auto ptu = hw::make_serial_ptu(options_for(dev));
  EXPECT_FALSE(dev.echo());
  EXPECT_FALSE(dev.verbose());
  EXPECT_EQ(dev.pan_speed(), steps_for(10, dev.options().pan_resolution));
  EXPECT_EQ(dev.tilt_speed(), steps_for(10, dev.options().tilt_resolution));
  EXPECT_EQ(dev.pan_acc(), steps_for(200, dev.options().pan_resolution));
  EXPECT_EQ(dev.tilt_acc(), steps_for(200, dev.options().tilt_resolution));
  EventLog log(*ptu);
  auto connected = log.find("ptu.connected");
  ASSERT_TRUE(connected);
  EXPECT_EQ(connected->payload["firmware"], dev.options().version);
  EXPECT_DOUBLE_EQ(connected->payload["tilt_resolution_arcsec"].get<double>(), 46.2857);
  EXPECT_FALSE(log.find("ptu.garbage")) << "the echo of ED is no garbage";
}

TEST(SerialPtu, StaleRepliesAtOpenAreSkipped) {
  // A previous owner's last queries are still on their way when the back-end opens the line.
  PtyPtu dev({.pan_start = 321});
  dev.set_reply_delay(0.5);
  {
    hw::serial::SerialPort previous(dev.path(), 9600);
    previous.write_all("PP TP PS ", 1);
    ASSERT_TRUE(dev.wait_until([&] { return dev.command_count() == 3; }));
  }
  dev.set_reply_delay(0);  // what the unit says from now on queues behind the late replies
  auto ptu = hw::make_serial_ptu(options_for(dev));
  EventLog log(*ptu);
  auto connected = log.find("ptu.connected");
  ASSERT_TRUE(connected);
  EXPECT_EQ(connected->payload["firmware"], dev.options().version);
  EXPECT_DOUBLE_EQ(connected->payload["pan_resolution_arcsec"].get<double>(), 185.1428);
  EXPECT_NEAR(ptu->state(0).pan, 321 * rad_per_step(185.1428), 1e-9);
  EXPECT_EQ(log.count("ptu.garbage"), 3u);  // each late reply, reported as not fitting
}

TEST(SerialPtu, AbsoluteMoveReachesTheTargetWithEachAxissResolution) {
  PtyPtu dev({.pan_start = 100, .tilt_start = -200});
  auto ptu = hw::make_serial_ptu(options_for(dev));
  EXPECT_NEAR(ptu->state(0).pan, 100 * rad_per_step(185.1428), 1e-9);
  EXPECT_NEAR(ptu->state(0).tilt, -200 * rad_per_step(46.2857), 1e-9);
  ptu->command({PtuCmd::Mode::absolute, 0.5, -0.3}, 0);
  long pan = steps_for(0.5, 185.1428), tilt = steps_for(-0.3, 46.2857);
  ASSERT_TRUE(dev.wait_until([&] { return dev.pan_steps() == pan && dev.tilt_steps() == tilt; }));
  ASSERT_TRUE(dev.wait_until([&] { return rests_at(*ptu, dev, pan, tilt); }));
  EXPECT_FALSE(ptu->state(0).at_limit);
}

TEST(SerialPtu, RelativeMovesAddToTheLastTarget) {
  PtyPtu dev;
  auto ptu = hw::make_serial_ptu(options_for(dev));
  ptu->command({PtuCmd::Mode::absolute, 0.2, 0.1}, 0);
  ASSERT_TRUE(dev.wait_until([&] { return rests_at(*ptu, dev, steps_for(0.2, 185.1428), steps_for(0.1, 46.2857)); }));
  ptu->command({PtuCmd::Mode::relative, 0.1, -0.2}, 0);  // at rest: sent as offsets
  ASSERT_TRUE(dev.wait_until([&] { return rests_at(*ptu, dev, steps_for(0.3, 185.1428), steps_for(-0.1, 46.2857)); }));
  std::vector<std::string> sent = dev.commands();
  EXPECT_NE(
      std::find(sent.begin(), sent.end(), "PO" + std::to_string(steps_for(0.3, 185.1428) - steps_for(0.2, 185.1428))),
      sent.end());
  // Two at once: the second one starts from the first one's target, sent or not.
  ptu->command({PtuCmd::Mode::relative, 0.4, 0.1}, 0);
  ptu->command({PtuCmd::Mode::relative, 0.4, 0.1}, 0);
  ASSERT_TRUE(dev.wait_until([&] { return rests_at(*ptu, dev, steps_for(1.1, 185.1428), steps_for(0.1, 46.2857)); }));
}

TEST(SerialPtu, TargetsBeyondTheLimitsAreClampedAndFlagged) {
  PtyPtu dev;
  auto ptu = hw::make_serial_ptu(options_for(dev));
  ptu->command({PtuCmd::Mode::absolute, 9, -9}, 0);
  EXPECT_TRUE(ptu->state(0).at_limit);
  long pan = static_cast<long>(std::floor(2.5 / rad_per_step(185.1428)));
  long tilt = static_cast<long>(std::ceil(-0.7 / rad_per_step(46.2857)));
  ASSERT_TRUE(dev.wait_until([&] { return rests_at(*ptu, dev, pan, tilt); }));
  ptu->command({PtuCmd::Mode::absolute, 0, 0}, 0);
  EXPECT_FALSE(ptu->state(0).at_limit);
}

TEST(SerialPtu, VerboseFeedbackAndEchoKeptOn) {
  // The unit starts terse with echo on; the back-end asks for verbose results and keeps the echo.
  PtyPtu dev({.verbose = false, .echo = true});
  auto o = options_for(dev);
  o.terse = false;
  o.disable_echo = false;
  auto ptu = hw::make_serial_ptu(o);
  EXPECT_TRUE(dev.verbose());
  EXPECT_TRUE(dev.echo());
  ptu->command({PtuCmd::Mode::absolute, -0.4, 0.2}, 0);
  ASSERT_TRUE(dev.wait_until([&] { return rests_at(*ptu, dev, steps_for(-0.4, 185.1428), steps_for(0.2, 46.2857)); }));
  EventLog log(*ptu);
  EXPECT_FALSE(log.find("ptu.garbage")) << log.find("ptu.garbage")->payload.dump();
  EXPECT_FALSE(log.find("ptu.timeout"));
}

TEST(SerialPtu, CookedLineIsPutInRawModeByTheBackEnd) {
  PtyPtu dev({.raw = false});  // the line discipline would echo and translate CRs
  auto ptu = hw::make_serial_ptu(options_for(dev));
  ptu->command({PtuCmd::Mode::absolute, 0.3, 0.3}, 0);
  ASSERT_TRUE(dev.wait_until([&] { return rests_at(*ptu, dev, steps_for(0.3, 185.1428), steps_for(0.3, 46.2857)); }));
}

TEST(SerialPtu, VelocityRunsTowardsTheLimitAndStopHolds) {
  PtyPtu dev;
  auto ptu = hw::make_serial_ptu(options_for(dev));
  ptu->command({PtuCmd::Mode::velocity, 2.0, 0}, 0);
  long top = static_cast<long>(std::floor(2.5 / rad_per_step(185.1428)));
  ASSERT_TRUE(dev.wait_until([&] { return dev.pan_target() == top && dev.pan_steps() > 200; }));
  EXPECT_EQ(dev.pan_speed(), steps_for(2.0, 185.1428));
  ASSERT_TRUE(dev.wait_until([&] { return ptu->state(0).moving && ptu->state(0).pan_speed > 1.0; }));
  ptu->stop(0);
  ASSERT_TRUE(dev.wait_until([&] { return dev.pan_target() < top && !dev.moving(); }));
  long held = dev.pan_steps();
  EXPECT_EQ(held, dev.pan_target());
  ASSERT_TRUE(dev.wait_until([&] { return rests_at(*ptu, dev, held, 0); }));
  // A position command after the speed command moves at full speed again.
  ptu->command({PtuCmd::Mode::absolute, 0, 0}, 0);
  ASSERT_TRUE(dev.wait_until([&] { return rests_at(*ptu, dev, 0, 0); }));
  EXPECT_EQ(dev.pan_speed(), steps_for(10, 185.1428));
}

TEST(SerialPtu, ErrorRepliesBecomeErrorEvents) {
  PtyPtu dev;
  auto o = options_for(dev);
  o.pan.max = 3.0;  // wider than the unit's own 2.77 rad: it refuses the target
  auto ptu = hw::make_serial_ptu(o);
  EventLog log(*ptu);
  ptu->command({PtuCmd::Mode::absolute, 1.0, 0}, 0);
  ASSERT_TRUE(dev.wait_until([&] { return dev.pan_steps() > 100; }));
  ptu->command({PtuCmd::Mode::absolute, 2.9, 0}, 0);  // on the way to 1.0
  ASSERT_TRUE(dev.wait_until([&] { return log.find("ptu.error").has_value(); }));
  auto e = log.find("ptu.error");
  EXPECT_EQ(e->payload["message"], "Maximum allowable Pan position exceeded");
  EXPECT_EQ(e->payload["command"], "PP" + std::to_string(steps_for(2.9, 185.1428)));
  // The refused target changed nothing: the unit ends its move to 1.0, and the state says so.
  ASSERT_TRUE(dev.wait_until([&] { return rests_at(*ptu, dev, steps_for(1.0, 185.1428), 0); }));
  // An injected refusal, then normal operation.
  dev.fail_next("Illegal command");
  ASSERT_TRUE(dev.wait_until([&] { return log.count("ptu.error") == 2; }));
  std::vector<std::string> messages;
  for (const auto& ev : log.seen)
    if (ev.name == "ptu.error") messages.push_back(ev.payload["message"]);
  EXPECT_EQ(messages.back(), "Illegal command");
  ptu->command({PtuCmd::Mode::absolute, 0.25, 0}, 0);
  ASSERT_TRUE(dev.wait_until([&] { return rests_at(*ptu, dev, steps_for(0.25, 185.1428), 0); }));
}

TEST(SerialPtu, AsyncLimitHitsBecomeLimitEvents) {
  PtyPtu dev;
  auto ptu = hw::make_serial_ptu(options_for(dev));
  EventLog log(*ptu);
  dev.inject_async_limit('P');
  dev.inject_async_limit('T');
  ASSERT_TRUE(dev.wait_until([&] { return log.count("ptu.limit") == 2; }));
  std::vector<std::string> axes;
  for (const auto& e : log.seen)
    if (e.name == "ptu.limit") axes.push_back(e.payload["axis"]);
  EXPECT_EQ(axes, (std::vector<std::string>{"pan", "tilt"}));
  EXPECT_TRUE(ptu->state(0).at_limit);
  EXPECT_FALSE(log.find("ptu.garbage"));
  EXPECT_FALSE(log.find("ptu.timeout"));
}

TEST(SerialPtu, GarbageIsReportedAndOperationContinues) {
  PtyPtu dev;
  auto ptu = hw::make_serial_ptu(options_for(dev));
  EventLog log(*ptu);
  dev.inject_garbage("\x01\xffzz");
  ASSERT_TRUE(dev.wait_until([&] { return log.find("ptu.garbage").has_value(); }));
  EXPECT_EQ(log.find("ptu.garbage")->payload["bytes"], "\\x01\\xffzz");
  dev.inject_garbage("\r* \x02\r");  // a broken reply line
  ASSERT_TRUE(dev.wait_until([&] { return log.count("ptu.garbage") == 2; }));
  ptu->command({PtuCmd::Mode::absolute, -0.6, -0.5}, 0);
  ASSERT_TRUE(dev.wait_until([&] { return rests_at(*ptu, dev, steps_for(-0.6, 185.1428), steps_for(-0.5, 46.2857)); }));
  EXPECT_FALSE(log.find("ptu.timeout"));
}

TEST(SerialPtu, MuteUnitTimesOutThenRecovers) {
  PtyPtu dev;
  auto ptu = hw::make_serial_ptu(options_for(dev, 0.3));
  EventLog log(*ptu);
  dev.set_mute(true);
  ASSERT_TRUE(dev.wait_until([&] { return log.find("ptu.timeout").has_value(); }));
  ptu->command({PtuCmd::Mode::absolute, 0.7, 0.2}, 0);  // waits for the unit to answer again
  dev.set_mute(false);
  ASSERT_TRUE(dev.wait_until([&] { return rests_at(*ptu, dev, steps_for(0.7, 185.1428), steps_for(0.2, 46.2857)); }));
  EXPECT_EQ(log.count("ptu.timeout"), 1u) << "one event per outage";
}

TEST(SerialPtu, LateRepliesAreNotTakenForTheNextOnes) {
  PtyPtu dev({.pan_start = 400, .tilt_start = -400});
  auto ptu = hw::make_serial_ptu(options_for(dev, 0.3));
  EventLog log(*ptu);
  dev.set_reply_delay(0.5);  // every reply comes after the back-end's 0.3 s
  ASSERT_TRUE(dev.wait_until([&] { return log.find("ptu.timeout").has_value(); }));
  dev.set_reply_delay(0);
  // Pan and tilt polls answered late would swap pan and tilt here, or give old positions.
  ptu->command({PtuCmd::Mode::absolute, -0.2, 0.3}, 0);
  ASSERT_TRUE(dev.wait_until([&] { return rests_at(*ptu, dev, steps_for(-0.2, 185.1428), steps_for(0.3, 46.2857)); }));
}

TEST(SerialPtu, CommandsAndDestructorDoNotWaitForAMuteUnit) {
  PtyPtu dev;
  auto o = options_for(dev);
  o.reply_timeout = 30;  // a blocking call would take this long
  auto ptu = hw::make_serial_ptu(o);
  dev.set_mute(true);
  size_t before = dev.command_count();
  ptu->command({PtuCmd::Mode::absolute, 1, 0}, 0);
  ASSERT_TRUE(dev.wait_until([&] { return dev.command_count() > before; }));  // a reply is awaited now
  auto calls = std::async(std::launch::async, [&] {
    ptu->command({PtuCmd::Mode::absolute, -1, 0}, 0);
    ptu->stop(0);
    (void)ptu->state(0);
    ptu.reset();
  });
  EXPECT_EQ(calls.wait_for(std::chrono::seconds(5)), std::future_status::ready);
}

TEST(SerialPtu, OneOwnerOfTheLineAtATime) {
  PtyPtu dev;
  {
    auto ptu = hw::make_serial_ptu(options_for(dev));
    EXPECT_THROW(hw::make_serial_ptu(options_for(dev)), ConfigError);  // busy
  }
  auto again = hw::make_serial_ptu(options_for(dev));  // free once the first has gone
  EXPECT_FALSE(again->state(0).moving);
}

TEST(SerialPtu, UnopenableOrSilentDevicesAreClearErrors) {
  hw::SerialPtuOptions o;
  o.device = "/nonexistent/ttyPTU";
  try {
    hw::make_serial_ptu(o);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyPTU"), std::string::npos) << e.what();
  }
  std::string file = ::testing::TempDir() + "/not_a_tty";
  std::ofstream(file) << "x";
  o.device = file;
  EXPECT_THROW(hw::make_serial_ptu(o), ConfigError);
  o.baud = 12345;
  EXPECT_THROW(hw::make_serial_ptu(o), ConfigError);

  PtyPtu dev;
  dev.set_mute(true);
  o = options_for(dev, 0.05);
  try {
    hw::make_serial_ptu(o);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no reply from the PTU on " + dev.path()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fovea::testing
