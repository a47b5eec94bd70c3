// Actuator safety (DESIGN §6, §11): command deadlines and the emergency stop. An input may declare
// a deadline; when no fresh packet arrives on it in time while its node is active — between two
// behaviours, after an upstream failure — the runtime calls the node's safe_action() once and
// publishes `command.timeout`. The next fresh command re-arms it. estop() takes every actuator's
// safe action at once and withholds their commands until release_estop().
#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>

#include "engine/runtime_impl.hpp"

namespace fovea {

void Runtime::Impl::arm_deadlines(size_t node, double now) {
  NodeState& st = *state[node];
  if (st.deadlines.empty()) return;
  std::lock_guard lock(st.act_mu);
  for (auto& d : st.deadlines) {
    d.last_fresh = now;
    d.fired = false;
  }
}

void Runtime::Impl::note_fresh(size_t node, std::span<Packet> in, double now) {
  for (auto& d : state[node]->deadlines) {
    const Packet& p = in[static_cast<size_t>(d.input)];
    if (!p || p.identity() == d.last_seen.identity()) continue;  // a latest input re-reads the same command
    d.last_seen = p;
    d.last_fresh = now;
    d.fired = false;
  }
}

void Runtime::Impl::publish_now(Event e) {
  e.epoch = epoch.load();
  e.stamp = clock->now();
  bus.publish(e);
}

// Caller holds gen_mu (shared is enough).
void Runtime::Impl::check_deadlines(double now) {
  for (size_t i = 0; i < state.size(); ++i) {
    NodeState& st = *state[i];
    if (st.deadlines.empty() || st.state.load() != Lifecycle::active || estopped.load()) continue;
    std::vector<Event> events;
    {
      std::lock_guard lock(st.act_mu);
      for (auto& d : st.deadlines) {
        if (d.fired || now - d.last_fresh < d.seconds) continue;
        d.fired = true;
        const PortSpec& port = plan.nodes[i].spec->inputs[static_cast<size_t>(d.input)];
        try {
          nodes[i]->safe_action(port.name);
        } catch (const std::exception& e) {
          spdlog::error("{}: safe action failed: {}", plan.nodes[i].id, e.what());
        }
        Event e;
        e.name = "command.timeout";
        e.node = plan.nodes[i].id;
        e.payload = {{"node", e.node}, {"input", port.name}, {"deadline", d.seconds},
                     {"action", port.safe_action}, {"since", now - d.last_fresh}};
        events.push_back(std::move(e));
      }
    }
    for (auto& e : events) publish_now(std::move(e));
  }
}

void Runtime::Impl::start_watchdog() {
  if (opt.deterministic || watchdog.joinable()) return;  // the deterministic driver checks between waves
  {
    std::shared_lock g(gen_mu);
    if (std::none_of(state.begin(), state.end(), [](const auto& s) { return !s->deadlines.empty(); })) return;
  }
  watchdog_stop = false;
  watchdog = std::thread([this] {
    while (!watchdog_stop.load() && !stopping.load()) {
      double due = std::numeric_limits<double>::infinity();
      {
        std::shared_lock g(gen_mu);
        check_deadlines(clock->now());
        for (size_t i = 0; i < state.size(); ++i) {
          NodeState& st = *state[i];
          if (st.deadlines.empty() || st.state.load() != Lifecycle::active) continue;
          std::lock_guard lock(st.act_mu);
          for (const auto& d : st.deadlines)
            if (!d.fired) due = std::min(due, d.last_fresh + d.seconds);
        }
      }
      // Fresh commands move deadlines later: waking at the earliest one and looking again is
      // enough. Re-check at least every 50 ms for deadlines armed after this computation.
      double now = clock->now();
      if (!clock->sleep_until(std::min(due, now + 0.05), watchdog_stop)) {
        if (watchdog_stop.load() || stopping.load()) break;
      }
    }
  });
}

void Runtime::Impl::stop_watchdog() {
  if (!watchdog.joinable()) return;
  watchdog_stop = true;
  clock->wake();
  watchdog.join();
}

void Runtime::Impl::estop(const std::string& reason) {
  estopped = true;
  json acted = json::array();
  {
    std::shared_lock g(gen_mu);
    for (size_t i = 0; i < state.size(); ++i) {
      NodeState& st = *state[i];
      if (st.deadlines.empty()) continue;
      std::lock_guard lock(st.act_mu);
      try {
        nodes[i]->safe_action("estop");
      } catch (const std::exception& e) {
        spdlog::error("{}: safe action failed: {}", plan.nodes[i].id, e.what());
      }
      for (auto& d : st.deadlines) d.fired = true;
      acted.push_back(plan.nodes[i].id);
    }
  }
  Event e;
  e.name = "engine.estop";
  e.node = "engine";
  e.payload = {{"reason", reason}, {"nodes", acted}};
  publish_now(std::move(e));
}

void Runtime::Impl::release_estop() {
  if (!estopped.exchange(false)) return;
  double now = clock->now();
  {
    std::shared_lock g(gen_mu);
    for (size_t i = 0; i < state.size(); ++i) arm_deadlines(i, now);
  }
  Event e;
  e.name = "engine.estop_released";
  e.node = "engine";
  publish_now(std::move(e));
}

}  // namespace fovea
