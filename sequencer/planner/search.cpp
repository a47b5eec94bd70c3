// A* with LM-cut, and the anytime GBFS/FF + weighted A* search (see search.hpp).
#include <time.h>

#include <algorithm>
#include <optional>
#include <queue>

#include "sequencer/planner/heuristics.hpp"
#include "sequencer/planner/search.hpp"
#include "sequencer/planner/state_registry.hpp"

namespace fovea::seq::planner {

namespace {

using Clock = std::chrono::steady_clock;
constexpr uint32_t kNone = UINT32_MAX;

// Per-state search data of one search (or one weighted A* iteration), indexed by registry id.
struct Nodes {
  std::vector<int> g;
  std::vector<uint32_t> parent;
  std::vector<int> op;
  std::vector<char> closed;
  void ensure(size_t n) {
    if (g.size() >= n) return;
    g.resize(n, kInfinity);
    parent.resize(n, kNone);
    op.resize(n, -1);
    closed.resize(n, 0);
  }
  void reset(size_t n) {
    g.assign(n, kInfinity);
    parent.assign(n, kNone);
    op.assign(n, -1);
    closed.assign(n, 0);
  }
  std::vector<int> trace(uint32_t id) const {
    std::vector<int> plan;
    for (; parent[id] != kNone; id = parent[id]) plan.push_back(op[id]);
    std::reverse(plan.begin(), plan.end());
    return plan;
  }
};

// Limits, checked every 64 calls so that the clock is not read per expansion.
class Watch {
 public:
  explicit Watch(const SearchLimits& l) : limits_(l) {}
  std::optional<SearchStatus> check(size_t states, std::string& why) {
    if ((ticks_++ & 63) != 0) return std::nullopt;  // the first call checks: a stopped token stops at once
    if (limits_.stop.stop_requested()) {
      why = "cancelled";
      return SearchStatus::cancelled;
    }
    if (Clock::now() >= limits_.deadline) {
      why = "time limit reached";
      return SearchStatus::timeout;
    }
    if (states >= limits_.max_states) {
      why = "state limit (" + std::to_string(limits_.max_states) + " states) reached";
      return SearchStatus::timeout;
    }
    return std::nullopt;
  }

 private:
  const SearchLimits& limits_;
  size_t ticks_ = 0;
};

int plan_cost(const Task& task, const std::vector<int>& plan) {
  int c = 0;
  for (int a : plan) c += task.actions[a].cost;
  return c;
}

// Open-list entry: smaller key first, then smaller h, then earlier insertion.
struct Entry {
  long long key;
  int h;
  uint64_t seq;
  uint32_t id;
  int g;
  bool operator>(const Entry& o) const {
    if (key != o.key) return key > o.key;
    if (h != o.h) return h > o.h;
    return seq > o.seq;
  }
};
using Open = std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>>;

// Registers and evaluates the initial state; false (and r says why) when it is a dead end.
template <class Heuristic>
bool start(const uint64_t* init, Heuristic& heuristic, StateRegistry& registry, std::vector<int>& h, SearchResult& r) {
  registry.insert(init);
  h.push_back(heuristic.evaluate(init));
  r.stats.evaluated = 1;
  r.stats.h_init = h[0];
  if (h[0] != kInfinity) return true;
  r.message = "no relaxed plan reaches the goal from the initial state";
  return false;
}

SearchResult astar_lmcut(const Task& task, const SearchLimits& limits) {
  SearchResult r;
  r.stats.search = "astar-lmcut";
  LMCutHeuristic lmcut(task);
  StateRegistry registry(task.words);
  std::vector<int> h;
  Nodes nodes;
  Watch watch(limits);
  std::vector<uint64_t> cur = task.initial_state(), next(task.words);
  if (!start(cur.data(), lmcut, registry, h, r)) return r;
  nodes.ensure(1);
  nodes.g[0] = 0;
  Open open;
  uint64_t seq = 0;
  open.push({h[0], h[0], seq++, 0, 0});
  while (!open.empty()) {
    if (auto st = watch.check(registry.size(), r.message)) {
      r.status = *st;
      return r;
    }
    Entry e = open.top();
    open.pop();
    if (nodes.closed[e.id] || e.g != nodes.g[e.id]) continue;  // stale: reached more cheaply since
    std::copy(registry.get(e.id), registry.get(e.id) + task.words, cur.begin());
    if (task.is_goal(cur.data())) {
      r.status = SearchStatus::solved;
      r.plan = nodes.trace(e.id);
      return r;
    }
    nodes.closed[e.id] = 1;
    ++r.stats.expanded;
    for (int a = 0; a < static_cast<int>(task.actions.size()); ++a) {
      if (!task.applicable(cur.data(), a)) continue;
      task.apply(cur.data(), a, next.data());
      ++r.stats.generated;
      auto [id, fresh] = registry.insert(next.data());
      if (fresh) {
        h.push_back(lmcut.evaluate(next.data()));
        ++r.stats.evaluated;
        nodes.ensure(registry.size());
      }
      if (h[id] == kInfinity) continue;
      const int g = e.g + task.actions[a].cost;
      if (g >= nodes.g[id]) continue;
      nodes.g[id] = g;
      nodes.parent[id] = e.id;
      nodes.op[id] = a;
      nodes.closed[id] = 0;  // reopened when it was closed: LM-cut is admissible, not consistent
      open.push({static_cast<long long>(g) + h[id], h[id], seq++, id, g});
    }
  }
  r.message = "every reachable state was explored: no plan exists";
  return r;
}

// The fast search: state registry and FF values shared by the greedy search and every weighted
// A* iteration, so no state is evaluated twice.
class AnytimeSearch {
 public:
  AnytimeSearch(const Task& task, const SearchLimits& limits)
      : task_(task), limits_(limits), ff_(task), registry_(task.words), watch_(limits), cur_(task.words),
        next_(task.words) {}

  SearchResult run() {
    r_.stats.search = "gbfs-ff+wastar-ff";
    std::vector<uint64_t> init = task_.initial_state();
    if (!start(init.data(), ff_, registry_, h_, r_)) return r_;
    r_.stats.lower_bound = LMCutHeuristic(task_).evaluate(init.data());
    if (!greedy()) return r_;
    std::vector<int> best = eliminate_redundant_actions(task_, r_.plan);
    r_.stats.first_plan_length = static_cast<int>(r_.plan.size());
    r_.status = SearchStatus::solved;
    r_.message = "weights used up";
    improvement_start_ = r_.stats.expanded;
    for (int weight2 : {10, 6, 4, 3, 2}) {  // twice the weight: 5, 3, 2, 1.5, 1
      if (plan_cost(task_, best) <= r_.stats.lower_bound) {
        r_.message = "plan length equals the LM-cut lower bound: optimal";
        break;
      }
      std::optional<std::vector<int>> better;
      std::optional<SearchStatus> stopped = weighted_astar(weight2, plan_cost(task_, best), better);
      if (stopped) {
        if (*stopped == SearchStatus::cancelled) {
          r_.status = SearchStatus::cancelled;
          r_.plan.clear();
          return r_;
        }
        r_.message = "improvement stopped: " + r_.message;
        break;
      }
      if (better) {
        best = eliminate_redundant_actions(task_, *better);
        ++r_.stats.improvements;
      }
      if (budget_spent_) {
        r_.message = "expansion budget of the improvement (" + std::to_string(limits_.improvement_expansions) + ") used up";
        break;
      }
      if (!better) {
        r_.message = "weighted A* exhausted its open list: no shorter plan exists";
        break;
      }
    }
    r_.plan = std::move(best);
    return r_;
  }

 private:
  // Evaluates a newly registered state; returns its h.
  int evaluate(uint32_t id, bool fresh) {
    if (fresh) {
      h_.push_back(ff_.evaluate(next_.data()));
      ++r_.stats.evaluated;
      nodes_.ensure(registry_.size());
    }
    return h_[id];
  }

  void load(uint32_t id) { std::copy(registry_.get(id), registry_.get(id) + task_.words, cur_.begin()); }

  // Greedy best-first search, helpful actions in a second open list boosted by 1000 on progress.
  bool greedy() {
    nodes_.reset(registry_.size());
    nodes_.g[0] = 0;
    Open all, helpful_open;
    uint64_t seq = 0;
    all.push({h_[0], h_[0], seq, 0, 0});
    helpful_open.push({h_[0], h_[0], seq++, 0, 0});
    int priority[2] = {0, 0};  // all, helpful
    int best_h = h_[0];
    std::vector<int> helpful;
    std::vector<char> is_helpful(task_.actions.size(), 0);
    for (;;) {
      if (auto st = watch_.check(registry_.size(), r_.message)) {
        r_.status = *st;
        return false;
      }
      if (all.empty() && helpful_open.empty()) {
        r_.message = "every reachable state was explored: no plan exists";
        return false;
      }
      int q = all.empty() ? 1 : helpful_open.empty() ? 0 : (priority[1] <= priority[0] ? 1 : 0);
      Open& open = q ? helpful_open : all;
      ++priority[q];
      Entry e = open.top();
      open.pop();
      if (nodes_.closed[e.id]) continue;
      nodes_.closed[e.id] = 1;
      load(e.id);
      if (task_.is_goal(cur_.data())) {
        r_.plan = nodes_.trace(e.id);
        return true;
      }
      ++r_.stats.expanded;
      ff_.evaluate(cur_.data(), &helpful);
      for (int a : helpful) is_helpful[a] = 1;
      for (int a = 0; a < static_cast<int>(task_.actions.size()); ++a) {
        if (!task_.applicable(cur_.data(), a)) continue;
        task_.apply(cur_.data(), a, next_.data());
        ++r_.stats.generated;
        auto [id, fresh] = registry_.insert(next_.data());
        int h = evaluate(id, fresh);
        if (nodes_.g[id] != kInfinity || h == kInfinity) continue;  // seen before, or a dead end
        nodes_.g[id] = e.g + task_.actions[a].cost;
        nodes_.parent[id] = e.id;
        nodes_.op[id] = a;
        if (h < best_h) {
          best_h = h;
          priority[1] -= 1000;
        }
        all.push({h, h, seq, id, nodes_.g[id]});
        if (is_helpful[a]) helpful_open.push({h, h, seq, id, nodes_.g[id]});
        ++seq;
      }
      for (int a : helpful) is_helpful[a] = 0;
    }
  }

  // One weighted A* (f = g + w·h, w = weight2 / 2) that prunes states whose plans could not be
  // shorter than `bound`. Returns a stop status when a limit ends it.
  std::optional<SearchStatus> weighted_astar(int weight2, int bound, std::optional<std::vector<int>>& better) {
    nodes_.reset(registry_.size());
    nodes_.g[0] = 0;
    Open open;
    uint64_t seq = 0;
    open.push({static_cast<long long>(weight2) * h_[0], h_[0], seq++, 0, 0});
    while (!open.empty()) {
      if (auto st = watch_.check(registry_.size(), r_.message)) return st;
      if (r_.stats.expanded - improvement_start_ >= limits_.improvement_expansions) {
        budget_spent_ = true;
        return std::nullopt;
      }
      Entry e = open.top();
      open.pop();
      if (nodes_.closed[e.id] || e.g != nodes_.g[e.id]) continue;
      load(e.id);
      if (task_.is_goal(cur_.data())) {
        better = nodes_.trace(e.id);
        return std::nullopt;
      }
      nodes_.closed[e.id] = 1;
      ++r_.stats.expanded;
      for (int a = 0; a < static_cast<int>(task_.actions.size()); ++a) {
        if (!task_.applicable(cur_.data(), a)) continue;
        task_.apply(cur_.data(), a, next_.data());
        ++r_.stats.generated;
        const int g = e.g + task_.actions[a].cost;
        if (g + (task_.is_goal(next_.data()) ? 0 : 1) >= bound) continue;  // cannot beat the best plan
        auto [id, fresh] = registry_.insert(next_.data());
        int h = evaluate(id, fresh);
        if (h == kInfinity || g >= nodes_.g[id]) continue;
        nodes_.g[id] = g;
        nodes_.parent[id] = e.id;
        nodes_.op[id] = a;
        nodes_.closed[id] = 0;
        open.push({2LL * g + static_cast<long long>(weight2) * h, h, seq++, id, g});
      }
    }
    return std::nullopt;
  }

  const Task& task_;
  const SearchLimits& limits_;
  size_t improvement_start_ = 0;
  bool budget_spent_ = false;
  FFHeuristic ff_;
  StateRegistry registry_;
  Watch watch_;
  std::vector<int> h_;
  Nodes nodes_;
  std::vector<uint64_t> cur_, next_;
  SearchResult r_;
};

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

std::vector<int> eliminate_redundant_actions(const Task& task, std::vector<int> plan) {
  std::vector<uint64_t> prefix = task.initial_state(), s(task.words);
  for (size_t i = 0; i < plan.size();) {
    // Try the plan without step i, skipping later steps that are no longer applicable.
    std::copy(prefix.begin(), prefix.end(), s.begin());
    std::vector<int> rest;
    for (size_t j = i + 1; j < plan.size(); ++j)
      if (task.applicable(s.data(), plan[j])) {
        task.apply(s.data(), plan[j], s.data());
        rest.push_back(plan[j]);
      }
    if (task.is_goal(s.data())) {
      plan.resize(i);
      plan.insert(plan.end(), rest.begin(), rest.end());
      continue;
    }
    task.apply(prefix.data(), plan[i], prefix.data());
    ++i;
  }
  return plan;
}

SearchResult search(const Task& task, SearchKind kind, const SearchLimits& limits) {
  const auto start = Clock::now();
  const double cpu_start = thread_cpu_seconds();
  SearchResult r;
  if (!task.impossible.empty()) {
    r.stats.search = kind == SearchKind::optimal ? "astar-lmcut" : "gbfs-ff+wastar-ff";
    r.message = task.impossible;
  } else if (kind == SearchKind::optimal) {
    r = astar_lmcut(task, limits);
  } else {
    r = AnytimeSearch(task, limits).run();
  }
  r.stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  r.stats.cpu_seconds = thread_cpu_seconds() - cpu_start;
  return r;
}

}  // namespace fovea::seq::planner
