#include "engine/clock.hpp"

#include <chrono>

namespace fovea {

namespace {
double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

SteadyClock::SteadyClock() : origin_(steady_seconds()) {}
double SteadyClock::now() const { return steady_seconds() - origin_; }
bool SteadyClock::sleep_until(double t, const std::atomic<bool>& cancel) {
  std::unique_lock lock(mu_);
  auto deadline = std::chrono::steady_clock::time_point(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(t + origin_)));
  cv_.wait_until(lock, deadline, [&] { return interrupted_ || cancel.load(); });
  return !interrupted_ && !cancel.load();
}
void SteadyClock::wake() {
  { std::lock_guard lock(mu_); }
  cv_.notify_all();
}
void SteadyClock::interrupt() {
  {
    std::lock_guard lock(mu_);
    interrupted_ = true;
  }
  cv_.notify_all();
}

double ManualClock::now() const {
  std::lock_guard lock(mu_);
  return now_;
}
bool ManualClock::sleep_until(double t, const std::atomic<bool>& cancel) {
  std::unique_lock lock(mu_);
  auto it = deadlines_.insert(t);
  cv_.notify_all();
  cv_.wait(lock, [&] { return now_ >= t || interrupted_ || cancel.load(); });
  deadlines_.erase(it);
  cv_.notify_all();  // wait_for_sleepers counts this thread no more
  return !interrupted_ && !cancel.load();
}
void ManualClock::wake() {
  { std::lock_guard lock(mu_); }
  cv_.notify_all();
}
void ManualClock::interrupt() {
  {
    std::lock_guard lock(mu_);
    interrupted_ = true;
  }
  cv_.notify_all();
}
void ManualClock::set(double t) {
  {
    std::lock_guard lock(mu_);
    if (t > now_) now_ = t;
  }
  cv_.notify_all();
}
int ManualClock::waiting_locked() const {
  return static_cast<int>(std::distance(deadlines_.upper_bound(now_), deadlines_.end()));
}
void ManualClock::wait_for_sleepers(int n) {
  std::unique_lock lock(mu_);
  cv_.wait(lock, [&] { return waiting_locked() >= n || interrupted_; });
}
int ManualClock::sleepers() const {
  std::lock_guard lock(mu_);
  return waiting_locked();
}

}  // namespace fovea
