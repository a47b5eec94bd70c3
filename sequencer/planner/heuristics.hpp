#pragma once
// Delete-relaxation heuristics over a grounded Task.
//
// * FF (Hoffmann & Nebel 2001): the cost of a relaxed plan extracted from h_add best supporters;
//   its actions applicable in the state are the *helpful actions* the greedy search prefers.
//   Not admissible: used by the fast search only.
// * LM-cut (Helmert & Domshlak 2009): repeatedly finds a cut of actions that every relaxed plan
//   must use (via h_max supporters), adds the cheapest cut cost and lowers the cut's costs.
//   Admissible, and much better informed than h_max alone (on blocksworld h_max is about half
//   the optimal length; LM-cut usually is the optimal length or within 2): the A* search uses it.
//
// Both ignore delete effects and negative conditions (dropping conditions is a relaxation, so
// LM-cut stays admissible). kInfinity means no relaxed plan exists: the state is a dead end.

#include <climits>
#include <cstdint>
#include <vector>

#include "sequencer/planner/task.hpp"

namespace fovea::seq::planner {

constexpr int kInfinity = INT_MAX;

// The task in the form the heuristics walk: one extra fact `top` (always true; the precondition of
// actions that have none) and one extra goal operator whose only effect is the fact `goal`.
struct RelaxedTask {
  explicit RelaxedTask(const Task& task);
  int facts = 0, ops = 0;  // including top/goal and the goal operator
  int top = 0, goal = 0, goal_op = 0;
  std::vector<std::vector<int>> pre, add;  // per operator
  std::vector<int> cost;                   // per operator
  std::vector<std::vector<int>> pre_of;    // fact → operators with it as a precondition
  std::vector<std::vector<int>> achievers; // fact → operators adding it
};

class FFHeuristic {
 public:
  explicit FFHeuristic(const Task& task);
  // The relaxed plan's cost, or kInfinity. `helpful` (if given) receives the relaxed plan's
  // actions whose preconditions hold in `state`, in ascending action order.
  int evaluate(const uint64_t* state, std::vector<int>* helpful = nullptr);

 private:
  const Task& task_;
  RelaxedTask rt_;
  std::vector<int> fact_cost_, best_achiever_, op_value_, remaining_;
  std::vector<char> done_, marked_;
};

class LMCutHeuristic {
 public:
  explicit LMCutHeuristic(const Task& task);
  int evaluate(const uint64_t* state);

 private:
  void hmax(const uint64_t* state);

  const Task& task_;
  RelaxedTask rt_;
  std::vector<int> op_cost_, fact_cost_, supporter_, remaining_, op_value_;
  std::vector<char> done_, goal_zone_, reached_, in_cut_;
  std::vector<int> stack_, cut_;
};

}  // namespace fovea::seq::planner
