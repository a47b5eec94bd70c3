#pragma once
// Last words on a crash (DESIGN §11, safety): a device registers the bytes that stop it and the
// file descriptor to write them to — a serial line, a command journal. When the process dies of
// SIGSEGV, SIGBUS, SIGILL, SIGFPE or SIGABRT, the handler writes every registered stop, then the
// signal takes the course it would have taken (the previous handler, a core dump). The handler
// only calls write(2), which is async-signal-safe, over a fixed table that registration fills
// without locks. SIGINT and SIGTERM take the orderly path instead: `fovea serve` puts the engine
// into emergency stop, so every actuator's safe action runs. SIGKILL cannot be caught: a real
// base needs its own command watchdog for that (DESIGN §11).

#include <string>

namespace fovea::hw {

class CrashStop {
 public:
  CrashStop() = default;
  // Registers `bytes` (at most 255) for `fd`; the fd must stay open while this object lives.
  CrashStop(int fd, std::string bytes);
  ~CrashStop();
  CrashStop(CrashStop&& o) noexcept;
  CrashStop& operator=(CrashStop&& o) noexcept;
  CrashStop(const CrashStop&) = delete;
  CrashStop& operator=(const CrashStop&) = delete;

  bool armed() const { return slot_ >= 0; }

 private:
  int slot_ = -1;
};

}  // namespace fovea::hw
