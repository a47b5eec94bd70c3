#include "hw/serial/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>
#include <sys/file.h>
#include <sys/ioctl.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <system_error>

#include "engine/node.hpp"

namespace fovea::hw::serial {

namespace {

std::system_error io_error(const std::string& path, const char* what) {
  return std::system_error(errno, std::generic_category(), path + ": " + what);
}

int to_ms(double seconds) {
  if (seconds <= 0) return 0;
  return static_cast<int>(std::ceil(std::min(seconds, 3600.0) * 1000));
}

}  // namespace

unsigned baud_constant(int baud) {
  switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    default:
      throw ConfigError("serial baud rate " + std::to_string(baud) +
                        " is not supported (1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200, 230400)");
  }
}

SerialPort::SerialPort(std::string path, int baud) : path_(std::move(path)) {
  speed_t speed = baud_constant(baud);
  fd_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw ConfigError("cannot open serial device " + path_ + ": " + std::strerror(errno));
  auto fail = [this](const std::string& why) {
    ::close(fd_);
    throw ConfigError(why);
  };
  // One owner per line, or each would get half the replies. The lock holds for every opener
  // (root too) that asks for it; TIOCEXCL, set below, also turns away other programs' opens
  // (but root's).
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0)
    fail("serial device " + path_ + " is in use: another program or node holds it");
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) fail(path_ + " is not a serial device (tcgetattr: " + std::strerror(errno) + ")");
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;  // ignore modem lines, enable the receiver
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 || ::tcsetattr(fd_, TCSANOW, &tio) != 0)
    fail("cannot set " + path_ + " to raw mode at " + std::to_string(baud) + " baud: " + std::strerror(errno));
  ::ioctl(fd_, TIOCEXCL);  // best effort: a pseudo-terminal may refuse it
  ::tcflush(fd_, TCIOFLUSH);
}

SerialPort::~SerialPort() {
  // The exclusive flag belongs to the terminal, not to this descriptor: clear it for the next
  // owner (a pseudo-terminal whose other side stays open keeps it otherwise).
  ::ioctl(fd_, TIOCNXCL);
  ::close(fd_);
}

SerialPort::Wait SerialPort::wait(double timeout_s, int wake_fd) const {
  pollfd fds[2] = {{fd_, POLLIN, 0}, {wake_fd, POLLIN, 0}};
  nfds_t n = wake_fd >= 0 ? 2 : 1;
  int r;
  do r = ::poll(fds, n, to_ms(timeout_s));
  while (r < 0 && errno == EINTR);
  if (r < 0) throw io_error(path_, "poll");
  if (r == 0) return Wait::timeout;
  if (n == 2 && (fds[1].revents & POLLIN)) return Wait::woken;
  if (fds[0].revents & POLLIN) return Wait::readable;
  if (fds[0].revents & (POLLHUP | POLLERR | POLLNVAL)) {
    errno = EIO;
    throw io_error(path_, "device hung up");
  }
  return Wait::timeout;
}

std::string SerialPort::read_available() {
  std::string out;
  char buf[512];
  for (;;) {
    ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n > 0) {
      out.append(buf, static_cast<size_t>(n));
      continue;
    }
    if (n == 0 || errno == EAGAIN || errno == EWOULDBLOCK) return out;
    if (errno == EINTR) continue;
    throw io_error(path_, "read");
  }
}

void SerialPort::write_all(std::string_view bytes, double timeout_s) {
  auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!bytes.empty()) {
    ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n > 0) {
      bytes.remove_prefix(static_cast<size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) throw io_error(path_, "write");
    double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    pollfd pfd{fd_, POLLOUT, 0};
    int r = left > 0 ? ::poll(&pfd, 1, to_ms(left)) : 0;
    if (r < 0 && errno != EINTR) throw io_error(path_, "poll");
    if (r == 0) {
      errno = ETIMEDOUT;
      throw io_error(path_, "write (output stays full)");
    }
  }
}

void SerialPort::discard_input() {
  ::tcflush(fd_, TCIFLUSH);
  (void)read_available();
}

}  // namespace fovea::hw::serial
