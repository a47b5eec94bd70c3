// StripsPlannerService (see strips_service.hpp): knowledge-base export, jobs, results.
#include "sequencer/planner/strips_service.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "sequencer/planner/validator.hpp"
#include "sequencer/term.hpp"

namespace fovea::seq::planner {

namespace {

std::string folded(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

struct Literal {
  bool negated = false;
  SExpr atom;
};

// `(and L...)` (nested) or one literal into literals; anything else is outside the fragment.
void goal_literals(const SExpr& g, std::vector<Literal>& out) {
  const std::string head = folded(std::string(g.head()));
  if (head == "and") {
    for (size_t i = 1; i < g.size(); ++i) goal_literals(g[i], out);
    return;
  }
  if (head == "not" && g.size() == 2 && g[1].is_list()) {
    out.push_back({true, g[1]});
    return;
  }
  if (head.empty() || head == "or" || head == "not" || head == "imply" || head == "forall" || head == "exists" ||
      head == "when")
    throw pddl::UnsupportedFeature(g.where, "goal " + g.str() + " is not a conjunction of literals");
  out.push_back({false, g});
}

// The export under construction: objects with their most specific type, facts, goal.
class Export {
 public:
  explicit Export(const pddl::Domain& d) : d_(d) {}

  // Whether `fact` belongs to the problem; records its objects. Throws for a goal atom that
  // cannot (`strict`).
  bool take(const SExpr& fact, bool strict) {
    const std::string pred = folded(std::string(fact.head()));
    const int p = pred.empty() ? -1 : d_.find_predicate(pred);
    if (p < 0 || d_.predicates[p].parameter_types.size() != fact.size() - 1) {
      if (!strict) return false;
      throw pddl::UnsupportedFeature(fact.where, p < 0 ? "goal predicate '" + std::string(fact.head()) + "' is not in domain " + d_.name
                                                        : "goal " + fact.str() + " has the wrong number of arguments");
    }
    for (size_t i = 1; i < fact.size(); ++i) {
      if (!fact[i].is_symbol() || fact[i].is_variable()) {
        if (!strict) return false;
        throw pddl::UnsupportedFeature(fact[i].where, "goal argument " + fact[i].str() + " is not an object name");
      }
    }
    for (size_t i = 1; i < fact.size(); ++i) note(fact[i].text, d_.predicates[p].parameter_types[i - 1]);
    return true;
  }

  void add_objects(pddl::ProblemBuilder& b) const {
    for (const auto& [name, type] : types_)
      if (d_.find_constant(name) < 0) b.object(name, d_.types[type].name);
  }
  std::map<std::string, std::string> spelling;

 private:
  void note(const std::string& symbol, int type) {
    const std::string name = folded(symbol);
    spelling.emplace(name, symbol);
    auto [it, fresh] = types_.emplace(name, type);
    if (fresh || d_.is_subtype(it->second, type)) return;
    if (d_.is_subtype(type, it->second)) {
      it->second = type;
      return;
    }
    throw pddl::UnsupportedFeature({}, "object " + symbol + " would be both a " + d_.types[it->second].name + " and a " +
                                           d_.types[type].name);
  }
  const pddl::Domain& d_;
  std::map<std::string, int> types_;  // sorted: the problem's objects in name order
};

std::vector<std::string> args_of(const SExpr& atom) {
  std::vector<std::string> a;
  for (size_t i = 1; i < atom.size(); ++i) a.push_back(atom[i].text);
  return a;
}

seq::PlanResult failure(seq::PlanResult::Status s, std::string reason) { return {s, {}, std::move(reason)}; }

}  // namespace

StripsPlannerService::StripsPlannerService(pddl::Domain domain, StripsServiceOptions options)
    : domain_(std::move(domain)), options_(options) {}

std::unique_ptr<StripsPlannerService> StripsPlannerService::from_file(const std::string& domain_file,
                                                                      StripsServiceOptions options) {
  return std::make_unique<StripsPlannerService>(pddl::read_domain_file(domain_file), options);
}

StripsPlannerService::~StripsPlannerService() = default;  // each PlannerJob cancels and joins

namespace {

// The problem, and the knowledge base's spelling of each (folded) object name in `spelling`.
pddl::Problem exported(const pddl::Domain& domain, const SExpr& goal, const KbSnapshot& snapshot,
                       std::map<std::string, std::string>& spelling) {
  Export ex(domain);
  std::vector<Literal> literals;
  goal_literals(goal, literals);
  for (const Literal& l : literals) ex.take(l.atom, true);
  std::vector<const SExpr*> facts;
  for (const SExpr& f : snapshot.facts)
    if (ex.take(f, false)) facts.push_back(&f);
  pddl::ProblemBuilder b(domain, "kb-" + std::to_string(snapshot.revision));
  ex.add_objects(b);
  for (const SExpr* f : facts) b.init(folded(std::string(f->head())), args_of(*f));
  for (const Literal& l : literals) b.goal(folded(std::string(l.atom.head())), args_of(l.atom), l.negated);
  spelling = std::move(ex.spelling);
  return b.problem();
}

}  // namespace

pddl::Problem StripsPlannerService::export_problem(const SExpr& goal, const KbSnapshot& snapshot) const {
  std::map<std::string, std::string> spelling;
  return exported(domain_, goal, snapshot, spelling);
}

PlanTicket StripsPlannerService::start(const SExpr& goal, const KbSnapshot& snapshot, double time_limit_s) {
  const PlanTicket ticket = next_++;
  Job job;
  try {
    job.problem = exported(domain_, goal, snapshot, job.spelling);
    PlannerOptions o;
    o.kind = options_.kind;
    o.time_limit = std::chrono::duration<double>(time_limit_s);
    o.max_states = options_.max_states;
    job.job = std::make_unique<PlannerJob>(domain_, job.problem, o);
  } catch (const pddl::UnsupportedFeature& e) {
    job.early = failure(seq::PlanResult::Status::unsupported, e.message());
  } catch (const std::invalid_argument& e) {
    job.early = failure(seq::PlanResult::Status::unsupported, e.what());
  }
  jobs_.emplace(ticket, std::move(job));
  return ticket;
}

seq::PlanResult StripsPlannerService::convert(const Job& job, const planner::PlanResult& r) const {
  using S = seq::PlanResult::Status;
  switch (r.status) {
    case PlanStatus::solved: break;
    case PlanStatus::unsolvable: return failure(S::unsolvable, r.message.empty() ? "no plan exists" : r.message);
    case PlanStatus::timeout:
    case PlanStatus::cancelled: return failure(S::timeout, r.message.empty() ? "search stopped before a plan" : r.message);
    case PlanStatus::unsupported: return failure(S::unsupported, r.message);
    case PlanStatus::error: return failure(S::unsupported, "planner error: " + r.message);
  }
  // solve() validated the plan already; checked again here because these steps move the robot.
  pddl::ValidationResult v = pddl::validate_plan(domain_, job.problem, r.plan);
  if (!v.valid()) return failure(S::unsupported, "planner error: the plan does not validate: " + v.reason);
  seq::PlanResult out;
  out.status = S::solved;
  for (const pddl::PlanStep& s : r.plan) {
    std::vector<SExpr> items{symbol(s.action)};
    for (const std::string& a : s.args) {
      auto it = job.spelling.find(a);
      items.push_back(symbol(it == job.spelling.end() ? a : it->second));
    }
    out.steps.push_back(list(std::move(items)));
  }
  out.reason = std::to_string(r.plan.size()) + " steps, " + std::to_string(r.stats.expanded) + " states expanded";
  return out;
}

std::optional<seq::PlanResult> StripsPlannerService::poll(PlanTicket ticket) {
  auto it = jobs_.find(ticket);
  if (it == jobs_.end()) return std::nullopt;
  std::optional<seq::PlanResult> out = it->second.early;
  if (!out) {
    std::optional<planner::PlanResult> r = it->second.job->poll();
    if (!r) return std::nullopt;
    out = convert(it->second, *r);
  }
  jobs_.erase(it);
  return out;
}

void StripsPlannerService::cancel(PlanTicket ticket) {
  auto it = jobs_.find(ticket);
  if (it == jobs_.end()) return;
  if (it->second.job) it->second.job->cancel();
  jobs_.erase(it);  // ~PlannerJob joins: the search checks the stop request every 64 expansions
}

void StripsPlannerService::wait(PlanTicket ticket) {
  auto it = jobs_.find(ticket);
  if (it != jobs_.end() && it->second.job) it->second.job->wait();
}

void StripsPlannerService::wait_all() {
  for (auto& [ticket, job] : jobs_)
    if (job.job) job.job->wait();
}

}  // namespace fovea::seq::planner
