#pragma once
// A serial line in raw mode (termios): 8N1, no flow control, no echo, no line editing, no CR/NL
// translation, at a given baud rate. Opened O_NOCTTY (a device must never become our controlling
// terminal) and O_NONBLOCK (every wait is a poll() with a timeout, so nothing blocks for good).
// The line is locked (flock) while open: a second owner gets a ConfigError rather than half the
// replies. Pseudo-terminals work the same way, which is how the tests talk to a simulated unit.

#include <string>
#include <string_view>

namespace fovea::hw::serial {

// The termios speed constant for a baud rate; throws ConfigError for a rate termios has no
// constant for.
unsigned baud_constant(int baud);

class SerialPort {
 public:
  // Throws ConfigError naming the path when it cannot be opened, is in use or is not a terminal.
  SerialPort(std::string path, int baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  const std::string& path() const { return path_; }
  int fd() const { return fd_; }

  enum class Wait { readable, woken, timeout };
  // Waits up to timeout_s for input, or for wake_fd (if >= 0) to become readable.
  Wait wait(double timeout_s, int wake_fd = -1) const;
  // Whatever input is there now, without waiting ("" when none). Throws std::system_error.
  std::string read_available();
  // Writes every byte, waiting for room up to timeout_s in all. Throws std::system_error naming
  // the device on an I/O error or when the line stays full (a stuck flow control, a dead adapter).
  void write_all(std::string_view bytes, double timeout_s);
  // Drops input received but not read (stale replies before a resynchronisation).
  void discard_input();

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace fovea::hw::serial
