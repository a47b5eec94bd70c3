#include "engine/events.hpp"

#include <algorithm>

namespace fovea {

json to_json(const Event& e) {
  return {{"event", e.name}, {"node", e.node}, {"seq", e.seq}, {"epoch", e.epoch}, {"stamp", e.stamp},
          {"payload", e.payload}};
}

bool glob_match(std::string_view p, std::string_view t) {
  // Iterative wildcard match with backtracking to the last '*'.
  size_t pi = 0, ti = 0, star = std::string_view::npos, mark = 0;
  while (ti < t.size()) {
    if (pi < p.size() && (p[pi] == t[ti] || p[pi] == '?')) {
      ++pi, ++ti;
    } else if (pi < p.size() && p[pi] == '*') {
      star = pi++;
      mark = ti;
    } else if (star != std::string_view::npos) {
      pi = star + 1;
      ti = ++mark;
    } else {
      return false;
    }
  }
  while (pi < p.size() && p[pi] == '*') ++pi;
  return pi == p.size();
}

int EventBus::subscribe(std::vector<std::string> patterns, std::vector<std::string> nodes, Handler handler) {
  std::lock_guard lock(mu_);
  int id = next_id_++;
  auto next = std::make_shared<std::vector<Subscription>>(*subs_);
  next->push_back({id, std::move(patterns), std::move(nodes), std::move(handler)});
  subs_ = std::move(next);
  return id;
}

void EventBus::unsubscribe(int id) {
  std::lock_guard lock(mu_);
  auto next = std::make_shared<std::vector<Subscription>>(*subs_);
  std::erase_if(*next, [&](const Subscription& s) { return s.id == id; });
  subs_ = std::move(next);
}

void EventBus::publish(const Event& e) const {
  std::shared_ptr<const std::vector<Subscription>> subs;
  {
    std::lock_guard lock(mu_);
    subs = subs_;
  }
  for (const auto& s : *subs) {
    bool name_ok = s.patterns.empty() ||
                   std::any_of(s.patterns.begin(), s.patterns.end(), [&](const auto& p) { return glob_match(p, e.name); });
    bool node_ok = s.nodes.empty() || std::find(s.nodes.begin(), s.nodes.end(), e.node) != s.nodes.end();
    if (name_ok && node_ok) s.handler(e);
  }
}

}  // namespace fovea
