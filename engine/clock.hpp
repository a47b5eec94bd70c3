#pragma once
// Engine clocks. Nodes and sources never read the wall clock directly: the runtime hands them one
// of these, so tests can run on a virtual or fake clock (DESIGN §5, GStreamer's test clock habit).

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <set>

namespace fovea {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now() const = 0;  // seconds
  // Blocks until now() >= t or interrupt(); returns false when interrupted.
  bool sleep_until(double t) { return sleep_until(t, never_); }
  // Same, also returning false once `cancel` is true and wake() was called: lets one thread stop
  // its sleep (the runtime's deadline watchdog) without interrupting the clock for everyone.
  virtual bool sleep_until(double t, const std::atomic<bool>& cancel) = 0;
  // Wakes every sleeper (used when the runtime stops). Sticky: later sleeps return at once.
  virtual void interrupt() = 0;
  // Makes sleepers re-check their cancel flags. Not sticky.
  virtual void wake() = 0;

 private:
  static inline const std::atomic<bool> never_{false};
};

// Monotonic wall time, starting at 0 when constructed.
class SteadyClock final : public Clock {
 public:
  SteadyClock();
  double now() const override;
  using Clock::sleep_until;
  bool sleep_until(double t, const std::atomic<bool>& cancel) override;
  void interrupt() override;
  void wake() override;

 private:
  double origin_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool interrupted_ = false;
};

// Time moves only when told: set() by the deterministic runtime, advance() by a test. Sleepers
// block until time reaches their deadline; wait_for_sleepers() lets a test synchronise with them
// without sleeping.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(double start = 0) : now_(start) {}
  double now() const override;
  using Clock::sleep_until;
  bool sleep_until(double t, const std::atomic<bool>& cancel) override;
  void interrupt() override;
  void wake() override;

  void set(double t);        // never moves backwards
  void advance(double dt) { set(now() + dt); }
  // Blocks until at least n threads sleep on this clock with a deadline still in the future (or it
  // is interrupted). A thread woken by set() but not yet running no longer counts.
  void wait_for_sleepers(int n);
  int sleepers() const;

 private:
  int waiting_locked() const;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  double now_;
  std::multiset<double> deadlines_;
  bool interrupted_ = false;
};

}  // namespace fovea
