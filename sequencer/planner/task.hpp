#pragma once
// A grounded STRIPS task: facts, ground actions over fact ids, initial state and goal, made from a
// parsed Domain and Problem by `ground`.
//
// Grounding instantiates every action schema with objects of the parameters' types. Conditions on
// static predicates (no action changes them) and equalities are decided there, against the initial
// state, so they never reach the search. Then a relaxed reachability fixpoint (delete effects
// ignored) keeps only actions whose positive preconditions can ever hold together in the relaxed
// sense and facts that can ever become true; a negative condition on a fact that can never be
// true is dropped. The search sees only fluent facts.
//
// A state is a bitset of fact ids in `words` 64-bit words. Effects follow PDDL: deletes first,
// then adds (an action that deletes and adds a fact leaves it true).

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "sequencer/planner/pddl.hpp"

namespace fovea::seq::planner {

struct GroundAction {
  pddl::PlanStep step;          // name and arguments in PDDL names
  std::vector<int> pre;         // facts that must be true
  std::vector<int> pre_false;   // facts that must be false (negative preconditions)
  std::vector<int> add, del;
  int cost = 1;                 // plan length is the cost: no :action-costs
};

struct Task {
  std::vector<std::string> facts;  // fact id → "(on a b)"
  std::vector<GroundAction> actions;
  std::vector<int> init;           // facts true initially
  std::vector<int> goal;           // facts that must be true at the end
  std::vector<int> goal_false;     // facts that must be false at the end
  std::string impossible;          // non-empty: the goal can never hold, and why (decided while grounding)
  int words = 1;                   // 64-bit words per state

  std::vector<uint64_t> initial_state() const;
  bool holds(const uint64_t* state, int fact) const { return (state[fact >> 6] >> (fact & 63)) & 1u; }
  bool applicable(const uint64_t* state, int action) const;
  void apply(const uint64_t* state, int action, uint64_t* out) const;  // out may be state
  bool is_goal(const uint64_t* state) const;
  std::vector<std::string> true_facts(const uint64_t* state) const;  // for messages and tests
};

// Grounding would make more candidate actions than the limit (a mistake in a KB export, or a
// hostile file): the caller reports it as an input error.
class GroundingLimit : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct GroundingOptions {
  size_t max_candidates = 2'000'000;  // schema instantiations tried, over all schemas
};

Task ground(const pddl::Domain& domain, const pddl::Problem& problem, GroundingOptions options = {});

}  // namespace fovea::seq::planner
