// The simulated PTU-D46's firmware: one thread that reads the line byte by byte, runs each
// command when its delimiter arrives, and integrates both axes' motion in 1 ms steps of real time.
#include "tests/hw/ptu_pty_device.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>
#include <sys/eventfd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>

namespace fovea::testing {

namespace {

double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::runtime_error sys_error(const std::string& what) {
  return std::runtime_error("PtyPtu: " + what + ": " + std::strerror(errno));
}

struct Motor {
  const char* name;  // "pan" / "tilt" in verbose results
  const char* Name;  // "Pan" / "Tilt" in messages
  long min, max;
  double resolution;
  double pos = 0, vel = 0;  // steps, steps/s
  long target = 0;
  long speed = 0, acc = 0;

  bool at_target() const { return pos == static_cast<double>(target) && vel == 0; }
  long where() const { return std::lround(pos); }

  // Speed towards the target, braking in time to stop on it, within the acceleration setting.
  void step(double dt) {
    double e = static_cast<double>(target) - pos;
    if (e == 0 && vel == 0) return;
    double a = static_cast<double>(acc);
    double want = std::copysign(std::min(static_cast<double>(speed), std::sqrt(2 * a * std::abs(e))), e);
    vel += std::clamp(want - vel, -a * dt, a * dt);
    double next = pos + vel * dt;
    if ((static_cast<double>(target) - next) * e <= 0) {  // reached or passed it: land
      pos = static_cast<double>(target);
      vel = 0;
    } else {
      pos = next;
    }
  }
};

}  // namespace

struct PtyPtu::Impl {
  PtyPtuOptions o;
  std::string path;
  int master = -1, slave = -1, wake = -1;
  std::thread thread;

  mutable std::mutex mu;  // guards everything below up to the thread-only part
  Motor pan{"pan", "Pan", 0, 0, 0}, tilt{"tilt", "Tilt", 0, 0, 0};
  bool verbose = true, echo = false, mute = false, quit = false;
  double delay = 0;
  std::optional<std::string> fail;
  std::string injected;  // faults to send between replies
  std::vector<std::string> commands;

  mutable std::mutex notify_mu;
  mutable std::condition_variable cv;

  // The firmware thread's own.
  std::string in, token;
  std::deque<std::pair<double, std::string>> out;  // (when it may leave, bytes)
  bool awaiting = false;                           // an `A` waits for the axes
  double last_step = 0;

  ~Impl() {
    for (int fd : {master, slave, wake})
      if (fd >= 0) ::close(fd);
  }

  template <class F>
  auto read(F f) const {
    std::lock_guard lock(mu);
    return f(*this);
  }
  // A change from the test's thread, then a wake-up so the firmware acts on it now.
  template <class F>
  void change(F f) {
    {
      std::lock_guard lock(mu);
      f(*this);
    }
    poke();
  }

  void poke() {
    uint64_t one = 1;
    (void)!::write(wake, &one, sizeof one);
  }

  void send(std::string bytes) {
    if (mute || bytes.empty()) return;
    out.emplace_back(seconds_now() + delay, std::move(bytes));
  }
  void ok() { send("*" + o.eol); }
  void result(const std::string& terse, const std::string& verbose_text) {
    send("* " + (verbose ? verbose_text : terse) + o.eol);
  }
  void error(const std::string& message) { send("! " + message + o.eol); }

  void axis_command(Motor& m, char what, bool has_arg, long n) {
    switch (what) {
      case 'P':
      case 'O':
        if (!has_arg) {
          long shown = what == 'P' ? m.where() : m.target;
          return result(std::to_string(shown), std::string("Current ") + (what == 'P' ? m.name : m.Name) +
                                                   " position is " + std::to_string(shown));
        }
        if (what == 'O') n += m.where();  // an offset from the current position
        if (n > m.max) return error(std::string("Maximum allowable ") + m.Name + " position exceeded");
        if (n < m.min) return error(std::string("Minimum allowable ") + m.Name + " position exceeded");
        m.target = n;
        return ok();
      case 'S':
        if (!has_arg)
          return result(std::to_string(m.speed),
                        std::string("Target ") + m.name + " speed is " + std::to_string(m.speed) + " positions/sec");
        if (n > o.max_speed) return error(std::string("Maximum allowable ") + m.Name + " speed exceeded");
        if (n < 1) return error(std::string("Minimum allowable ") + m.Name + " speed exceeded");
        m.speed = n;
        return ok();
      case 'A':
        if (!has_arg)
          return result(std::to_string(m.acc),
                        std::string(m.Name) + " acceleration is " + std::to_string(m.acc) + " positions/sec^2");
        if (n > o.max_acc || n < 1) return error(std::string("Illegal ") + m.name + " acceleration argument");
        m.acc = n;
        return ok();
      case 'R': {
        if (has_arg) return error("Illegal argument");
        char res[32];
        std::snprintf(res, sizeof res, "%.4f", m.resolution);
        return result(res, std::string(res) + " seconds arc per " + m.Name + " position");
      }
      default: return error("Illegal command");
    }
  }

  void run_command(const std::string& tok) {
    commands.push_back(tok);
    if (fail) {
      std::string m = *std::exchange(fail, std::nullopt);
      return error(m);
    }
    size_t letters = 0;
    while (letters < tok.size() && std::isalpha(static_cast<unsigned char>(tok[letters]))) ++letters;
    std::string op = tok.substr(0, letters), arg = tok.substr(letters);
    bool has_arg = !arg.empty();
    long n = 0;
    if (has_arg) {
      char* end = nullptr;
      errno = 0;
      n = std::strtol(arg.c_str(), &end, 10);
      if (*end != '\0' || errno == ERANGE || !(std::isdigit(static_cast<unsigned char>(arg.back()))))
        return error("Illegal argument");
    }
    if (op.size() == 2 && (op[0] == 'P' || op[0] == 'T') && std::string("POSAR").find(op[1]) != std::string::npos)
      return axis_command(op[0] == 'P' ? pan : tilt, op[1], has_arg, n);
    if (has_arg) return error("Illegal argument");
    if (op == "A") {
      awaiting = true;  // answered by the firmware loop once both axes are there
    } else if (op == "FV" || op == "FT") {
      verbose = op == "FV";
      ok();
    } else if (op == "F") {
      result(verbose ? "ASCII verbose mode" : "ASCII terse mode", verbose ? "ASCII verbose mode" : "ASCII terse mode");
    } else if (op == "EE" || op == "ED") {
      echo = op == "EE";
      ok();
    } else if (op == "E") {
      result(echo ? "Echoing ON" : "Echoing OFF", echo ? "Echoing ON" : "Echoing OFF");
    } else if (op == "V") {
      result(o.version, o.version);
    } else {
      error("Illegal command");
    }
  }

  // Consumes input until it is used up or an `A` has to wait for the axes.
  void read_commands() {
    for (;;) {
      if (awaiting) {
        if (!pan.at_target() || !tilt.at_target()) return;
        awaiting = false;
        ok();
      }
      if (in.empty()) return;
      char c = in.front();
      in.erase(0, 1);
      if (echo) send(std::string(1, c));
      if (c == ' ' || c == '\r' || c == '\n') {
        if (!token.empty()) run_command(std::exchange(token, {}));
      } else if (token.size() < 64) {
        token += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      }
    }
  }

  void move(double now) {
    if (pan.at_target() && tilt.at_target()) {
      last_step = now;
      return;
    }
    while (last_step < now) {
      double dt = std::min(1e-3, now - last_step);
      pan.step(dt);
      tilt.step(dt);
      last_step += dt;
    }
  }

  void write_due(double now) {
    while (!out.empty() && out.front().first <= now) {
      std::string& bytes = out.front().second;
      ssize_t n = ::write(master, bytes.data(), bytes.size());
      if (n < 0) return;  // full (EAGAIN): the rest goes at the next turn
      bytes.erase(0, static_cast<size_t>(n));
      if (bytes.empty()) out.pop_front();
    }
  }

  void loop() {
    for (;;) {
      int timeout = -1;
      {
        std::lock_guard lock(mu);
        if (quit) return;
        if (!pan.at_target() || !tilt.at_target() || awaiting || !out.empty()) timeout = 1;
      }
      pollfd fds[2] = {{master, POLLIN, 0}, {wake, POLLIN, 0}};
      if (::poll(fds, 2, timeout) < 0 && errno != EINTR) return;
      if (fds[1].revents & POLLIN) {
        uint64_t n;
        (void)!::read(wake, &n, sizeof n);
      }
      char buf[256];
      std::string got;
      for (ssize_t n; (fds[0].revents & POLLIN) && (n = ::read(master, buf, sizeof buf)) > 0;)
        got.append(buf, static_cast<size_t>(n));
      {
        std::lock_guard lock(mu);
        double now = seconds_now();
        move(now);
        in += got;
        send(std::exchange(injected, {}));
        read_commands();
        write_due(now);
      }
      { std::lock_guard lock(notify_mu); }
      cv.notify_all();
    }
  }
};

PtyPtu::PtyPtu(PtyPtuOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.o = std::move(options);
  d.pan = {"pan", "Pan", d.o.pan_min, d.o.pan_max, d.o.pan_resolution};
  d.tilt = {"tilt", "Tilt", d.o.tilt_min, d.o.tilt_max, d.o.tilt_resolution};
  for (Motor* m : {&d.pan, &d.tilt}) {
    m->speed = d.o.speed;
    m->acc = d.o.acc;
  }
  d.pan.pos = static_cast<double>(d.pan.target = d.o.pan_start);
  d.tilt.pos = static_cast<double>(d.tilt.target = d.o.tilt_start);
  d.verbose = d.o.verbose;
  d.echo = d.o.echo;

  d.master = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (d.master < 0) throw sys_error("posix_openpt");
  char name[128];
  if (::grantpt(d.master) != 0 || ::unlockpt(d.master) != 0 || ::ptsname_r(d.master, name, sizeof name) != 0)
    throw sys_error("grantpt/unlockpt/ptsname");
  d.path = name;
  // Hold the slave side open for the unit's lifetime: with no slave open, the master reads EIO.
  d.slave = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (d.slave < 0) throw sys_error("open " + d.path);
  if (d.o.raw) {
    termios tio{};
    if (::tcgetattr(d.slave, &tio) != 0) throw sys_error("tcgetattr");
    ::cfmakeraw(&tio);
    if (::tcsetattr(d.slave, TCSANOW, &tio) != 0) throw sys_error("tcsetattr");
  }
  ::fcntl(d.master, F_SETFL, ::fcntl(d.master, F_GETFL) | O_NONBLOCK);
  d.wake = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (d.wake < 0) throw sys_error("eventfd");
  d.last_step = seconds_now();
  d.thread = std::thread([&d] { d.loop(); });
}

PtyPtu::~PtyPtu() {
  {
    std::lock_guard lock(impl_->mu);
    impl_->quit = true;
  }
  impl_->poke();
  impl_->thread.join();
}

const std::string& PtyPtu::path() const { return impl_->path; }
const PtyPtuOptions& PtyPtu::options() const { return impl_->o; }

long PtyPtu::pan_steps() const {
  return impl_->read([](const Impl& d) { return d.pan.where(); });
}
long PtyPtu::tilt_steps() const {
  return impl_->read([](const Impl& d) { return d.tilt.where(); });
}
long PtyPtu::pan_target() const {
  return impl_->read([](const Impl& d) { return d.pan.target; });
}
long PtyPtu::tilt_target() const {
  return impl_->read([](const Impl& d) { return d.tilt.target; });
}
long PtyPtu::pan_speed() const {
  return impl_->read([](const Impl& d) { return d.pan.speed; });
}
long PtyPtu::tilt_speed() const {
  return impl_->read([](const Impl& d) { return d.tilt.speed; });
}
long PtyPtu::pan_acc() const {
  return impl_->read([](const Impl& d) { return d.pan.acc; });
}
long PtyPtu::tilt_acc() const {
  return impl_->read([](const Impl& d) { return d.tilt.acc; });
}
bool PtyPtu::verbose() const {
  return impl_->read([](const Impl& d) { return d.verbose; });
}
bool PtyPtu::echo() const {
  return impl_->read([](const Impl& d) { return d.echo; });
}
bool PtyPtu::moving() const {
  return impl_->read([](const Impl& d) { return !d.pan.at_target() || !d.tilt.at_target(); });
}
std::vector<std::string> PtyPtu::commands() const {
  return impl_->read([](const Impl& d) { return d.commands; });
}
size_t PtyPtu::command_count() const {
  return impl_->read([](const Impl& d) { return d.commands.size(); });
}

void PtyPtu::inject_async_limit(char axis) {
  impl_->change([axis](Impl& d) { d.injected += std::string("!") + axis; });
}
void PtyPtu::inject_garbage(std::string bytes) {
  impl_->change([&bytes](Impl& d) { d.injected += bytes; });
}
void PtyPtu::set_mute(bool mute) {
  impl_->change([mute](Impl& d) { d.mute = mute; });
}
void PtyPtu::fail_next(std::string message) {
  impl_->change([&message](Impl& d) { d.fail = std::move(message); });
}
void PtyPtu::set_reply_delay(double seconds) {
  impl_->change([seconds](Impl& d) { d.delay = seconds; });
}

bool PtyPtu::wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout) const {
  auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock lock(impl_->notify_mu);
  while (!pred())
    if (impl_->cv.wait_until(lock, deadline) == std::cv_status::timeout) return pred();
  return true;
}

}  // namespace fovea::testing
