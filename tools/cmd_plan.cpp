// `fovea plan DOMAIN PROBLEM [--optimal] [--time-limit S]`: the STRIPS planner on PDDL files
// (DESIGN §13): the plan on stdout, one `(action arg ...)` per line, statistics on `;` lines;
// exit 0 solved, 3 proved unsolvable, 4 time limit, 2 input error.
#include <cstdio>
#include <iostream>

#include "sequencer/planner/heuristics.hpp"
#include "sequencer/planner/planner.hpp"
#include "tools/cli.hpp"

namespace fovea::cli {

namespace {

constexpr int kUnsolvable = 3;
constexpr int kTimeLimit = 4;

int plan(const std::string& domain_file, const std::string& problem_file, bool optimal, double time_limit) {
  using namespace fovea::seq;
  pddl::Domain domain;
  pddl::Problem problem;
  try {
    domain = pddl::read_domain_file(domain_file);
    problem = pddl::read_problem_file(problem_file, domain);
  } catch (const SyntaxError& e) {
    std::cerr << e.what() << "\n";
    return kUsage;
  }
  planner::PlannerOptions options;
  options.kind = optimal ? planner::SearchKind::optimal : planner::SearchKind::fast;
  options.time_limit = std::chrono::duration<double>(time_limit);
  planner::PlanResult r = planner::solve(domain, problem, options);
  for (const pddl::PlanStep& step : r.plan) std::cout << step.str() << "\n";
  const planner::SearchStats& s = r.stats;
  std::printf("; search: %s\n; status: %s\n", s.search.c_str(), planner::to_string(r.status));
  if (r.status == planner::PlanStatus::solved) std::printf("; plan length: %zu\n", r.plan.size());
  else std::printf("; reason: %s\n", r.message.c_str());
  std::printf("; expanded: %zu\n; generated: %zu\n; evaluated: %zu\n", s.expanded, s.generated, s.evaluated);
  std::printf("; time: %.4f s\n; cpu time: %.4f s\n; grounding time: %.4f s\n", s.seconds, s.cpu_seconds,
              r.grounding_seconds);
  if (s.h_init == planner::kInfinity) std::printf("; h(init): infinity\n");
  else std::printf("; h(init): %d\n", s.h_init);
  if (s.first_plan_length >= 0)
    std::printf("; first plan length: %d\n; lower bound: %d\n; improvements: %d (%s)\n", s.first_plan_length,
                s.lower_bound, s.improvements, r.message.c_str());
  std::printf("; facts: %zu\n; actions: %zu\n", r.facts, r.actions);
  std::fflush(stdout);
  switch (r.status) {
    case planner::PlanStatus::solved: return kOk;
    case planner::PlanStatus::unsolvable: return kUnsolvable;
    case planner::PlanStatus::timeout:
    case planner::PlanStatus::cancelled: return kTimeLimit;
    case planner::PlanStatus::unsupported:
    case planner::PlanStatus::error: std::cerr << "fovea plan: " << r.message << "\n"; return kUsage;
  }
  return kRuntimeFailure;
}

}  // namespace

void add_plan(CLI::App& app, GlobalOptions& /*g*/) {
  struct A {
    std::string domain, problem;
    bool optimal = false;
    double time_limit = 60;
  };
  auto a = std::make_shared<A>();
  auto* cmd = app.add_subcommand(
      "plan", "plan with the STRIPS planner on PDDL files (:strips :typing :equality :negative-preconditions)");
  cmd->add_option("domain", a->domain, "PDDL domain file")->required();
  cmd->add_option("problem", a->problem, "PDDL problem file")->required();
  cmd->add_flag("--optimal", a->optimal, "A* with LM-cut: a shortest plan (default: fast anytime search, GBFS/FF then weighted A*)");
  cmd->add_option("--time-limit", a->time_limit, "seconds; the fast search returns its best plan so far at the limit")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->footer("Prints the plan, one (action arg ...) per line, then statistics on lines starting with ';'.\n"
              "Exit codes: 0 solved, 2 input error or unsupported feature, 3 proved unsolvable, 4 time limit.");
  cmd->callback([a] { throw ExitWith{plan(a->domain, a->problem, a->optimal, a->time_limit)}; });
}

}  // namespace fovea::cli
