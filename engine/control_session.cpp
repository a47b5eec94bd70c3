#include "engine/control_session.hpp"

namespace fovea::control {

EventQueue::EventQueue(size_t capacity, std::function<void()> wake)
    : capacity_(capacity == 0 ? 1 : capacity), wake_(std::move(wake)) {}

void EventQueue::push(const Event& e) {
  std::lock_guard lock(mu_);
  if (closed_) return;
  if (events_.size() >= capacity_) {
    events_.pop_front();
    ++dropped_;
    dropped_total_.fetch_add(1, std::memory_order_relaxed);
  }
  events_.push_back(e);
  // Under the lock, so close() cannot return between the check and the call. The wake is a
  // non-blocking eventfd write in the socket server.
  if (!woken_ && wake_) {
    woken_ = true;
    wake_();
  }
}

int64_t EventQueue::take(std::deque<Event>& out) {
  std::lock_guard lock(mu_);
  woken_ = false;
  for (auto& e : events_) out.push_back(std::move(e));
  events_.clear();
  int64_t d = dropped_;
  dropped_ = 0;
  return d;
}

void EventQueue::close() {
  std::lock_guard lock(mu_);
  closed_ = true;
  events_.clear();
}

}  // namespace fovea::control
