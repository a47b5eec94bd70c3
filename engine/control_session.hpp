#pragma once
// One control client's state: whether it has said `hello` (with the token, over TCP), its event
// subscriptions, and the bounded queue its events wait in. The EventBus handler of a subscription
// only enqueues (on the engine's thread, never touching a socket); the socket thread drains the
// queue and writes. A full queue drops its oldest event and counts the drop: a slow subscriber
// never blocks the engine.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "engine/events.hpp"

namespace fovea::control {

inline constexpr size_t kDefaultEventQueue = 4096;  // events per client

class EventQueue {
 public:
  // `wake` is called, at most once until the next take(), when an event arrives; it must not block.
  EventQueue(size_t capacity, std::function<void()> wake);
  void push(const Event& e);
  // Moves every queued event to `out`; returns how many were dropped since the last take().
  int64_t take(std::deque<Event>& out);
  // After close() returns, push() neither queues nor wakes: the socket may be gone.
  void close();
  size_t capacity() const { return capacity_; }
  int64_t dropped_total() const { return dropped_total_.load(std::memory_order_relaxed); }

 private:
  const size_t capacity_;
  std::function<void()> wake_;
  std::mutex mu_;
  std::deque<Event> events_;
  int64_t dropped_ = 0;
  bool closed_ = false;
  bool woken_ = false;
  std::atomic<int64_t> dropped_total_{0};
};

struct Session {
  std::string peer;          // "unix" or "tcp:127.0.0.1:40312", for logs
  bool needs_token = false;  // TCP: every op but hello is `unauthorized` until hello carries the token
  bool authenticated = false;
  std::shared_ptr<EventQueue> events;
  std::vector<int> subscriptions;  // EventBus ids
};

}  // namespace fovea::control

namespace fovea::control {

// What a transport needs from the control operations: sessions and one reply line per request
// line. ControlServer is the real one; the socket tests plug in a fake.
class LineService {
 public:
  virtual ~LineService() = default;
  virtual std::unique_ptr<Session> open_session(std::string peer, bool needs_token, std::function<void()> wake) = 0;
  virtual std::string handle_line(std::string_view line, Session& s) = 0;  // the reply, with '\n'
  virtual void close_session(Session& s) = 0;
};

}  // namespace fovea::control
