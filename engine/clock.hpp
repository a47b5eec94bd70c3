#pragma once
// Engine clocks. Nodes and sources never read the wall clock directly: the runtime hands them one
// of these, so tests can run on a virtual or fake clock (DESIGN §5, GStreamer's test clock habit).

#include <condition_variable>
#include <mutex>
#include <set>

namespace fovea {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now() const = 0;  // seconds
  // Blocks until now() >= t or interrupt(); returns false when interrupted.
  virtual bool sleep_until(double t) = 0;
  // Wakes every sleeper (used when the runtime stops).
  virtual void interrupt() = 0;
};

// Monotonic wall time, starting at 0 when constructed.
class SteadyClock final : public Clock {
 public:
  SteadyClock();
  double now() const override;
  bool sleep_until(double t) override;
  void interrupt() override;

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
  bool sleep_until(double t) override;
  void interrupt() override;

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
