#pragma once
// What the agenda interpreter asks when a task net reaches `(plan <goal>)` (DESIGN §10): start a
// planning job on a knowledge-base snapshot, poll it each step, cancel it when the task is halted.
// The interface is asynchronous so that a planner running on its own thread (the STRIPS planner
// of sequencer/planner/) never blocks a step; the agenda itself stays single-threaded and enforces
// the time limit on its own (virtual) clock as well. Tests implement it with scripted results.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sequencer/kb.hpp"

namespace fovea::seq {

using PlanTicket = uint64_t;

struct PlanResult {
  enum class Status { solved, unsolvable, timeout, unsupported };
  Status status = Status::solved;
  std::vector<SExpr> steps;  // when solved: ground actions in PDDL names, e.g. (unstack box-a box-b)
  std::string reason;        // why not solved (or statistics when solved), one sentence
};


class PlannerService {
 public:
  virtual ~PlannerService() = default;
  // Starts planning for `goal` (a conjunction `(and ...)` or one literal) from the facts of
  // `snapshot`; returns at once.
  virtual PlanTicket start(const SExpr& goal, const KbSnapshot& snapshot, double time_limit_s) = 0;
  // The result once there is one (then the ticket is spent), nullopt while still planning.
  virtual std::optional<PlanResult> poll(PlanTicket ticket) = 0;
  // Stops the job; a spent or unknown ticket is ignored.
  virtual void cancel(PlanTicket ticket) = 0;
};

inline const char* status_name(PlanResult::Status s) {
  switch (s) {
    case PlanResult::Status::solved: return "solved";
    case PlanResult::Status::unsolvable: return "unsolvable";
    case PlanResult::Status::timeout: return "timeout";
    case PlanResult::Status::unsupported: return "unsupported";
  }
  return "?";
}

}  // namespace fovea::seq
