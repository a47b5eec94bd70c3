#pragma once
// The agenda's planner service over the STRIPS planner (DESIGN §10): `(plan <goal>)` in a task
// net becomes a PlannerJob on its own thread, planning from the knowledge base's snapshot.
//
// Export ("the selected part of the knowledge base"): a fact is part of the problem when its head
// is a predicate of the domain with the same arity, e.g. `(on c b)`, `(handempty)`; every other
// fact — `(box a)`, frame facts, object attributes — stays out. The problem's objects are the
// symbols those facts and the goal mention (minus the domain's constants); an object's type is the
// most specific parameter type of the places it occurs in (`a` in `(on a b)` is a `block`), so the
// knowledge base needs no type facts. Names are folded to lower case like parsed PDDL; plan steps
// come back in the knowledge base's spelling.
//
// Results: solved (the steps, validated against the exported problem once more before the agenda
// splices them), unsolvable, timeout (the wall-time limit of the job; the agenda enforces the same
// limit on its virtual clock), unsupported (a goal outside the fragment — `or`, an unknown
// predicate, a numeric argument — or facts that give an object two unrelated types; also planner
// errors such as a task too large to ground). A problem the export rejects is answered on the
// first poll, without a thread.
//
// Threading: start/poll/cancel/wait are called from the agenda's thread only; each job's search
// runs on its own std::jthread (PlannerJob). `wait` is for deterministic runs (tests, `fovea
// agenda` on the virtual clock): block until the job has ended, so that the next step's poll
// sees the result no matter how fast the machine is.

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "sequencer/planner/planner.hpp"
#include "sequencer/planner_service.hpp"

namespace fovea::seq::planner {

struct StripsServiceOptions {
  SearchKind kind = SearchKind::fast;
  size_t max_states = 2'000'000;
};

class StripsPlannerService : public PlannerService {
 public:
  explicit StripsPlannerService(pddl::Domain domain, StripsServiceOptions options = {});
  // Reads the domain file; throws SyntaxError (file:line:col) when it is malformed.
  static std::unique_ptr<StripsPlannerService> from_file(const std::string& domain_file,
                                                         StripsServiceOptions options = {});
  ~StripsPlannerService() override;  // cancels and joins every running job

  PlanTicket start(const SExpr& goal, const KbSnapshot& snapshot, double time_limit_s) override;
  std::optional<seq::PlanResult> poll(PlanTicket ticket) override;
  void cancel(PlanTicket ticket) override;

  // Blocks until the job has a result (no-op for a spent or unknown ticket).
  void wait(PlanTicket ticket);
  void wait_all();
  size_t running() const { return jobs_.size(); }

  // The problem `goal` and `snapshot` export to. Throws pddl::UnsupportedFeature naming what
  // (and std::invalid_argument from ProblemBuilder for what it rejects).
  pddl::Problem export_problem(const SExpr& goal, const KbSnapshot& snapshot) const;
  const pddl::Domain& domain() const { return domain_; }

 private:
  struct Job {
    std::unique_ptr<PlannerJob> job;
    std::optional<seq::PlanResult> early;  // the export's verdict, when no job was started
    pddl::Problem problem;
    std::map<std::string, std::string> spelling;  // folded object name → knowledge-base symbol
  };
  seq::PlanResult convert(const Job& job, const planner::PlanResult& r) const;

  pddl::Domain domain_;
  StripsServiceOptions options_;
  std::map<PlanTicket, Job> jobs_;
  PlanTicket next_ = 1;
};

}  // namespace fovea::seq::planner
