#include "hw/crash_stop.hpp"

#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace fovea::hw {

namespace {

constexpr int kFree = -1, kFilling = -2;

struct Slot {
  std::atomic<int> fd{kFree};
  char bytes[256]{};
  size_t len = 0;
};

std::array<Slot, 32> g_slots;
constexpr std::array<int, 5> kSignals{SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT};
struct sigaction g_previous[NSIG];

std::atomic<bool> g_fired{false};  // lock-free, so async-signal-safe

void on_crash(int sig) {
  if (g_fired.exchange(true)) {
    // Re-entered: a sanitizer that keeps its own handler in front of ours may route the raised
    // signal back here. The stops went out already; die the default way.
    signal(sig, SIG_DFL);
    raise(sig);
    return;
  }
  for (auto& s : g_slots) {
    int fd = s.fd.load(std::memory_order_acquire);
    if (fd < 0) continue;
    for (size_t done = 0; done < s.len;) {
      ssize_t n = ::write(fd, s.bytes + done, s.len - done);
      if (n <= 0) break;
      done += static_cast<size_t>(n);
    }
  }
  // The previous disposition (a sanitizer's report, the default core dump) takes over: the signal,
  // blocked while this handler runs, is raised again and delivered to it when the handler returns
  // (a signal sent by kill() or raise() would otherwise be lost; a real fault would re-fault).
  sigaction(sig, &g_previous[sig], nullptr);
  raise(sig);
}

void install_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : kSignals) {
      struct sigaction sa {};
      sa.sa_handler = on_crash;
      sigemptyset(&sa.sa_mask);
      sa.sa_flags = SA_ONSTACK;
      sigaction(sig, &sa, &g_previous[sig]);
    }
  });
}

}  // namespace

CrashStop::CrashStop(int fd, std::string bytes) {
  if (fd < 0) throw std::invalid_argument("crash stop: no file descriptor");
  if (bytes.size() > sizeof(Slot::bytes)) throw std::invalid_argument("crash stop: more than 256 bytes");
  install_once();
  for (size_t i = 0; i < g_slots.size(); ++i) {
    int expected = kFree;
    if (!g_slots[i].fd.compare_exchange_strong(expected, kFilling)) continue;
    std::memcpy(g_slots[i].bytes, bytes.data(), bytes.size());
    g_slots[i].len = bytes.size();
    g_slots[i].fd.store(fd, std::memory_order_release);
    slot_ = static_cast<int>(i);
    return;
  }
  throw std::runtime_error("crash stop: more than 32 devices registered");
}

CrashStop::~CrashStop() {
  if (slot_ >= 0) g_slots[static_cast<size_t>(slot_)].fd.store(kFree, std::memory_order_release);
}

CrashStop::CrashStop(CrashStop&& o) noexcept : slot_(o.slot_) { o.slot_ = -1; }

CrashStop& CrashStop::operator=(CrashStop&& o) noexcept {
  if (this != &o) {
    if (slot_ >= 0) g_slots[static_cast<size_t>(slot_)].fd.store(kFree, std::memory_order_release);
    slot_ = o.slot_;
    o.slot_ = -1;
  }
  return *this;
}

}  // namespace fovea::hw
