#pragma once
// The two searches over a grounded Task.
//
// * optimal: A* with LM-cut (admissible), reopening states reached again more cheaply. Returns
//   a shortest plan, or proves there is none.
// * fast (anytime): greedy best-first search with FF and helpful actions (two open lists, the
//   helpful one boosted on progress, as in Fast Downward's LAMA configuration) finds a first
//   plan; action elimination drops steps that are not needed; then weighted A* with FF and
//   decreasing weights (5, 3, 2, 1.5, 1), pruning every state whose g already reaches the best
//   plan's length, improves it. It stops when the weights or the expansion budget are used up,
//   at the time limit (the best plan so far is the result), when the plan's length equals the
//   LM-cut lower bound of the initial state, or when a weighted A* exhausts its open list (no
//   shorter plan exists). Plain GBFS/FF gives blocksworld plans ~1.6x optimal; action
//   elimination alone brings instances 1-12 within 1.2x, the improvement phase mostly to optimal.
//
// Both check the stop token and the deadline every 64 expansions (cooperative cancel), and stop
// at `max_states` stored states (memory). Results are deterministic for a given task as long as
// no limit is hit.

#include <chrono>
#include <cstddef>
#include <stop_token>
#include <string>
#include <vector>

#include "sequencer/planner/task.hpp"

namespace fovea::seq::planner {

enum class SearchKind { fast, optimal };

struct SearchLimits {
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  std::stop_token stop;
  size_t max_states = 20'000'000;
  // Fast search: expansions the improvement phase may spend after the first plan. A budget in
  // expansions rather than seconds keeps the result the same on a loaded machine.
  size_t improvement_expansions = 3'000;
};

enum class SearchStatus { solved, unsolvable, timeout, cancelled };

struct SearchStats {
  std::string search;       // "astar-lmcut" or "gbfs-ff+wastar-ff"
  size_t expanded = 0, generated = 0, evaluated = 0;
  int h_init = -1;          // the search's heuristic on the initial state (kInfinity: dead end)
  int lower_bound = -1;     // fast search: LM-cut of the initial state
  int first_plan_length = -1;  // fast search: length of the GBFS plan before improvement
  int improvements = 0;     // fast search: better plans found after the first
  double seconds = 0;       // wall time of the search (grounding not included)
  double cpu_seconds = 0;   // CPU time of the searching thread: the figure to compare on a loaded machine
};

struct SearchResult {
  SearchStatus status = SearchStatus::unsolvable;
  std::vector<int> plan;  // action ids of the task
  SearchStats stats;
  std::string message;    // why, when not solved (or how the improvement ended)
};

SearchResult search(const Task& task, SearchKind kind, const SearchLimits& limits = {});

// Greedy action elimination (Nakhost & Müller 2010): removes each step, together with the later
// steps that then become inapplicable, when the rest still reaches the goal. `plan` must be valid.
std::vector<int> eliminate_redundant_actions(const Task& task, std::vector<int> plan);

}  // namespace fovea::seq::planner
