// FF and LM-cut over the delete relaxation (see heuristics.hpp).
#include <algorithm>
#include <functional>
#include <queue>

#include "sequencer/planner/heuristics.hpp"

namespace fovea::seq::planner {

RelaxedTask::RelaxedTask(const Task& task) {
  const int n = static_cast<int>(task.facts.size());
  top = n;
  goal = n + 1;
  facts = n + 2;
  const int a = static_cast<int>(task.actions.size());
  goal_op = a;
  ops = a + 1;
  pre.resize(ops);
  add.resize(ops);
  cost.resize(ops, 0);
  for (int o = 0; o < a; ++o) {
    const GroundAction& ga = task.actions[o];
    pre[o] = ga.pre.empty() ? std::vector<int>{top} : ga.pre;
    add[o] = ga.add;
    cost[o] = ga.cost;
  }
  pre[goal_op] = task.goal.empty() ? std::vector<int>{top} : task.goal;
  add[goal_op] = {goal};
  pre_of.resize(facts);
  achievers.resize(facts);
  for (int o = 0; o < ops; ++o) {
    for (int f : pre[o]) pre_of[f].push_back(o);
    for (int f : add[o]) achievers[f].push_back(o);
  }
}

namespace {

using Entry = std::pair<int, int>;  // (cost, fact)
using MinHeap = std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>>;

// Facts of the state plus `top`, at cost 0.
void seed(const Task& task, const RelaxedTask& rt, const uint64_t* state, std::vector<int>& fact_cost, MinHeap& heap) {
  for (int f = 0; f < rt.top; ++f)
    if (task.holds(state, f)) {
      fact_cost[f] = 0;
      heap.push({0, f});
    }
  fact_cost[rt.top] = 0;
  heap.push({0, rt.top});
}

int saturating_add(int a, int b) { return (a > kInfinity / 2 || b > kInfinity / 2) ? kInfinity / 2 : a + b; }

}  // namespace

FFHeuristic::FFHeuristic(const Task& task) : task_(task), rt_(task) {}

int FFHeuristic::evaluate(const uint64_t* state, std::vector<int>* helpful) {
  if (helpful) helpful->clear();
  fact_cost_.assign(rt_.facts, kInfinity);
  best_achiever_.assign(rt_.facts, -1);
  op_value_.assign(rt_.ops, 0);
  done_.assign(rt_.facts, 0);
  remaining_.resize(rt_.ops);
  for (int o = 0; o < rt_.ops; ++o) remaining_[o] = static_cast<int>(rt_.pre[o].size());
  MinHeap heap;
  seed(task_, rt_, state, fact_cost_, heap);
  // Generalised Dijkstra for h_add: an operator fires when its last precondition is final.
  while (!heap.empty() && !done_[rt_.goal]) {
    auto [c, f] = heap.top();
    heap.pop();
    if (done_[f] || c != fact_cost_[f]) continue;
    done_[f] = 1;
    for (int o : rt_.pre_of[f]) {
      op_value_[o] = saturating_add(op_value_[o], c);
      if (--remaining_[o] > 0) continue;
      const int v = saturating_add(op_value_[o], rt_.cost[o]);
      for (int e : rt_.add[o])
        if (v < fact_cost_[e]) {
          fact_cost_[e] = v;
          best_achiever_[e] = o;
          heap.push({v, e});
        }
    }
  }
  if (!done_[rt_.goal]) return kInfinity;
  // Relaxed plan: best achievers backwards from the goal operator's preconditions.
  marked_.assign(rt_.ops, 0);
  std::vector<int> open(rt_.pre[rt_.goal_op]);
  std::vector<char> seen(rt_.facts, 0);
  int h = 0;
  while (!open.empty()) {
    int f = open.back();
    open.pop_back();
    if (seen[f] || fact_cost_[f] == 0) continue;
    seen[f] = 1;
    int o = best_achiever_[f];
    if (marked_[o]) continue;
    marked_[o] = 1;
    h += rt_.cost[o];
    if (helpful && op_value_[o] == 0) helpful->push_back(o);
    for (int p : rt_.pre[o]) open.push_back(p);
  }
  if (helpful) std::sort(helpful->begin(), helpful->end());
  return h;
}

LMCutHeuristic::LMCutHeuristic(const Task& task) : task_(task), rt_(task) {}

// h_max under the current operator costs; supporter_[o] is the precondition that set o's value.
void LMCutHeuristic::hmax(const uint64_t* state) {
  fact_cost_.assign(rt_.facts, kInfinity);
  done_.assign(rt_.facts, 0);
  supporter_.assign(rt_.ops, -1);
  remaining_.resize(rt_.ops);
  for (int o = 0; o < rt_.ops; ++o) remaining_[o] = static_cast<int>(rt_.pre[o].size());
  MinHeap heap;
  seed(task_, rt_, state, fact_cost_, heap);
  while (!heap.empty()) {
    auto [c, f] = heap.top();
    heap.pop();
    if (done_[f] || c != fact_cost_[f]) continue;
    done_[f] = 1;
    for (int o : rt_.pre_of[f]) {
      if (--remaining_[o] > 0) continue;
      supporter_[o] = f;  // popped last, so the most expensive precondition
      const int v = saturating_add(c, op_cost_[o]);
      for (int e : rt_.add[o])
        if (v < fact_cost_[e]) {
          fact_cost_[e] = v;
          heap.push({v, e});
        }
    }
  }
}

int LMCutHeuristic::evaluate(const uint64_t* state) {
  op_cost_ = rt_.cost;
  int h = 0;
  for (;;) {
    hmax(state);
    if (fact_cost_[rt_.goal] == kInfinity) return kInfinity;
    if (fact_cost_[rt_.goal] == 0) return h;
    // Goal zone: facts from which the goal is reached through zero-cost supporters.
    goal_zone_.assign(rt_.facts, 0);
    goal_zone_[rt_.goal] = 1;
    stack_.assign(1, rt_.goal);
    while (!stack_.empty()) {
      int f = stack_.back();
      stack_.pop_back();
      for (int o : rt_.achievers[f]) {
        int s = supporter_[o];
        if (s < 0 || op_cost_[o] != 0 || goal_zone_[s]) continue;
        goal_zone_[s] = 1;
        stack_.push_back(s);
      }
    }
    // Forward from the state without entering the goal zone; operators crossing into it form the cut.
    reached_.assign(rt_.facts, 0);
    in_cut_.assign(rt_.ops, 0);
    cut_.clear();
    stack_.clear();
    for (int f = 0; f < rt_.top; ++f)
      if (task_.holds(state, f)) {
        reached_[f] = 1;
        stack_.push_back(f);
      }
    reached_[rt_.top] = 1;
    stack_.push_back(rt_.top);
    while (!stack_.empty()) {
      int f = stack_.back();
      stack_.pop_back();
      for (int o : rt_.pre_of[f]) {
        if (supporter_[o] != f) continue;
        bool crosses = false;
        for (int e : rt_.add[o]) crosses = crosses || goal_zone_[e];
        if (crosses) {
          if (!in_cut_[o]) {
            in_cut_[o] = 1;
            cut_.push_back(o);
          }
          continue;
        }
        for (int e : rt_.add[o])
          if (!reached_[e]) {
            reached_[e] = 1;
            stack_.push_back(e);
          }
      }
    }
    int m = kInfinity;
    for (int o : cut_) m = std::min(m, op_cost_[o]);
    if (cut_.empty() || m <= 0) return h;  // cannot happen for a finite h_max > 0; be safe
    h += m;
    for (int o : cut_) op_cost_[o] -= m;
  }
}

}  // namespace fovea::seq::planner
