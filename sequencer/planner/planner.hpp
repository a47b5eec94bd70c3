#pragma once
// The planner's entry points: `solve` (ground, search, validate; synchronous) and PlannerJob
// (the same on its own thread, for the task-net interpreter's `(plan <goal>)`).
//
// Typical use from the interpreter, which steps on the engine clock and must never block:
//
//   pddl::Problem p = pddl::ProblemBuilder(domain, "get-box")
//                         .object("box1", "block").object("box2", "block")
//                         .init("on", {"box2", "box1"}).init("clear", {"box2"}) ...
//                         .goal("holding", {"box1"}).problem();
//   PlannerJob job(domain, p, {.kind = SearchKind::fast, .time_limit = std::chrono::seconds(2)});
//   ... each step:  if (auto r = job.poll()) { if (r->status == PlanStatus::solved) splice(r->plan); }
//   ... on halt:    job.cancel();  // or just destroy the job: the destructor cancels and joins
//
// The time limit is wall time (planning is computation, not robot time); the search checks it and
// the cancel request every 64 expansions. A solved plan has been validated against the domain
// and problem (validator.hpp) before it is returned.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>

#include "sequencer/planner/pddl.hpp"
#include "sequencer/planner/search.hpp"

namespace fovea::seq::planner {

enum class PlanStatus {
  solved,       // plan holds a valid plan (empty when the goal already holds)
  unsolvable,   // proved: no plan exists
  timeout,      // time or state limit reached before a plan was found
  cancelled,    // cancel() (or the job's destruction) stopped the search
  unsupported,  // the PDDL uses a feature outside :strips :typing :equality :negative-preconditions
  error,        // malformed input, or a problem too large to ground
};
const char* to_string(PlanStatus status);

struct PlannerOptions {
  SearchKind kind = SearchKind::fast;
  std::chrono::duration<double> time_limit = std::chrono::seconds(10);
  size_t max_states = 20'000'000;
  size_t improvement_expansions = 3'000;  // fast search only, see search.hpp
};

struct PlanResult {
  PlanStatus status = PlanStatus::error;
  pddl::Plan plan;
  SearchStats stats;
  size_t facts = 0, actions = 0;  // size of the grounded task
  double grounding_seconds = 0;
  std::string message;            // why, when not solved; file:line:col for input errors
};

// Never throws: input problems become `error` / `unsupported` results.
PlanResult solve(const pddl::Domain& domain, const pddl::Problem& problem, const PlannerOptions& options,
                 std::stop_token stop = {});
// Parses the two texts first (file names are used in error messages).
PlanResult solve_text(std::string_view domain_text, std::string_view problem_text, const PlannerOptions& options,
                      std::stop_token stop = {}, const std::string& domain_file = "domain.pddl",
                      const std::string& problem_file = "problem.pddl");

// One planning request running on a std::jthread from construction on.
class PlannerJob {
 public:
  PlannerJob(pddl::Domain domain, pddl::Problem problem, PlannerOptions options = {});
  PlannerJob(std::string domain_text, std::string problem_text, PlannerOptions options = {});
  ~PlannerJob();  // cancels and joins
  PlannerJob(const PlannerJob&) = delete;
  PlannerJob& operator=(const PlannerJob&) = delete;

  // Non-blocking: the result once the search has ended, nullopt while it runs.
  std::optional<PlanResult> poll() const;
  // Asks the search to stop; poll() then returns `cancelled` (or the result, had it ended first).
  void cancel();
  // Blocks until the result is there (tools and tests; the interpreter polls).
  PlanResult wait() const;

 private:
  explicit PlannerJob(std::function<PlanResult(std::stop_token)> work);
  struct Shared {
    mutable std::mutex mutex;
    mutable std::condition_variable done;
    std::optional<PlanResult> result;
  };
  std::shared_ptr<Shared> shared_;
  std::jthread thread_;
};

}  // namespace fovea::seq::planner
