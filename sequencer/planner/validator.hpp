#pragma once
// Plan validation against the parsed domain and problem (not the grounded task, so it also checks
// the grounding): applies each step to the initial state, checking the step's action and
// arguments exist with the right types and every precondition holds; finally checks the goal.
// The first failure is reported with its step and why, e.g.
//   "step 3 (stack a b): precondition (clear b) is false".

#include <string>

#include "sequencer/planner/pddl.hpp"

namespace fovea::seq::pddl {

struct ValidationResult {
  enum class Failure { none, unknown_action, bad_arguments, precondition, goal };
  Failure failure = Failure::none;
  size_t step = 0;     // index of the failing step; the plan's length when the goal fails
  std::string reason;  // empty when valid
  bool valid() const { return failure == Failure::none; }
};

ValidationResult validate_plan(const Domain& domain, const Problem& problem, const Plan& plan);

}  // namespace fovea::seq::pddl
