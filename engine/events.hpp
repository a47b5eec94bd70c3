#pragma once
// Events (DESIGN §7): named, with the emitting node, wave seq, epoch, stamp and a JSON payload.
// Subscribers filter by name pattern ('*' matches any run of characters) and node id.

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/packet.hpp"

namespace fovea {

struct Event {
  std::string name;
  std::string node;
  int64_t seq = 0;
  uint64_t epoch = 0;
  double stamp = 0;
  json payload = json::object();
};
json to_json(const Event& e);

bool glob_match(std::string_view pattern, std::string_view text);

class EventBus {
 public:
  using Handler = std::function<void(const Event&)>;
  // Empty patterns match every name; empty nodes match every node.
  int subscribe(std::vector<std::string> patterns, std::vector<std::string> nodes, Handler handler);
  void unsubscribe(int id);
  // Delivers to every matching subscriber, in subscription order, on the caller's thread.
  void publish(const Event& e) const;

 private:
  struct Subscription {
    int id;
    std::vector<std::string> patterns, nodes;
    Handler handler;
  };
  // Copy-on-write list: publish() calls handlers outside the lock, so a handler may subscribe.
  mutable std::mutex mu_;
  std::shared_ptr<const std::vector<Subscription>> subs_ = std::make_shared<std::vector<Subscription>>();
  int next_id_ = 1;
};

}  // namespace fovea
