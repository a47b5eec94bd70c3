// solve() and PlannerJob (see planner.hpp).
#include "sequencer/planner/planner.hpp"

#include "sequencer/planner/task.hpp"
#include "sequencer/planner/validator.hpp"

namespace fovea::seq::planner {

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::solved: return "solved";
    case PlanStatus::unsolvable: return "unsolvable";
    case PlanStatus::timeout: return "timeout";
    case PlanStatus::cancelled: return "cancelled";
    case PlanStatus::unsupported: return "unsupported";
    case PlanStatus::error: return "error";
  }
  return "error";
}

PlanResult solve(const pddl::Domain& domain, const pddl::Problem& problem, const PlannerOptions& options,
                 std::stop_token stop) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  PlanResult r;
  Task task;
  try {
    task = ground(domain, problem);
  } catch (const GroundingLimit& e) {
    r.message = e.what();
    return r;
  }
  r.grounding_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  r.facts = task.facts.size();
  r.actions = task.actions.size();
  SearchLimits limits;
  limits.deadline = start + std::chrono::duration_cast<Clock::duration>(options.time_limit);
  limits.stop = std::move(stop);
  limits.max_states = options.max_states;
  limits.improvement_expansions = options.improvement_expansions;
  SearchResult s = search(task, options.kind, limits);
  r.stats = s.stats;
  r.message = s.message;
  switch (s.status) {
    case SearchStatus::solved: r.status = PlanStatus::solved; break;
    case SearchStatus::unsolvable: r.status = PlanStatus::unsolvable; break;
    case SearchStatus::timeout: r.status = PlanStatus::timeout; break;
    case SearchStatus::cancelled: r.status = PlanStatus::cancelled; break;
  }
  if (r.status != PlanStatus::solved) return r;
  for (int a : s.plan) r.plan.push_back(task.actions[a].step);
  pddl::ValidationResult v = pddl::validate_plan(domain, problem, r.plan);
  if (!v.valid()) {  // a planner bug: never hand an invalid plan to the robot
    r.status = PlanStatus::error;
    r.message = "internal error, the plan found does not validate: " + v.reason;
    r.plan.clear();
  }
  return r;
}

PlanResult solve_text(std::string_view domain_text, std::string_view problem_text, const PlannerOptions& options,
                      std::stop_token stop, const std::string& domain_file, const std::string& problem_file) {
  PlanResult r;
  try {
    pddl::Domain d = pddl::parse_domain_text(domain_text, domain_file);
    pddl::Problem p = pddl::parse_problem_text(problem_text, d, problem_file);
    return solve(d, p, options, std::move(stop));
  } catch (const pddl::UnsupportedFeature& e) {
    r.status = PlanStatus::unsupported;
    r.message = e.what();
  } catch (const SyntaxError& e) {
    r.status = PlanStatus::error;
    r.message = e.what();
  }
  return r;
}

PlannerJob::PlannerJob(std::function<PlanResult(std::stop_token)> work) : shared_(std::make_shared<Shared>()) {
  thread_ = std::jthread([shared = shared_, work = std::move(work)](std::stop_token stop) {
    PlanResult r;
    try {
      r = work(stop);
    } catch (const std::exception& e) {  // e.g. std::bad_alloc: reported, never terminate()
      r.status = PlanStatus::error;
      r.message = e.what();
    }
    std::lock_guard lock(shared->mutex);
    shared->result = std::move(r);
    shared->done.notify_all();
  });
}

PlannerJob::PlannerJob(pddl::Domain domain, pddl::Problem problem, PlannerOptions options)
    : PlannerJob([d = std::move(domain), p = std::move(problem), options](std::stop_token stop) {
        return solve(d, p, options, std::move(stop));
      }) {}

PlannerJob::PlannerJob(std::string domain_text, std::string problem_text, PlannerOptions options)
    : PlannerJob([d = std::move(domain_text), p = std::move(problem_text), options](std::stop_token stop) {
        return solve_text(d, p, options, std::move(stop));
      }) {}

PlannerJob::~PlannerJob() {
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();
}

std::optional<PlanResult> PlannerJob::poll() const {
  std::lock_guard lock(shared_->mutex);
  return shared_->result;
}

void PlannerJob::cancel() { thread_.request_stop(); }

PlanResult PlannerJob::wait() const {
  std::unique_lock lock(shared_->mutex);
  shared_->done.wait(lock, [&] { return shared_->result.has_value(); });
  return *shared_->result;
}

}  // namespace fovea::seq::planner
