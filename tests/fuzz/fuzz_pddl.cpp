// Fuzz target for the PDDL parser and grounding (DESIGN §10, §12): any text is either a domain
// followed by a problem that parse, ground and search within small limits, or a SyntaxError
// (UnsupportedFeature included) or a GroundingLimit; it never crashes, hangs, leaks or throws
// anything else.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sequencer/planner/search.hpp"
#include "sequencer/planner/task.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fovea::seq;
  std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    std::vector<SExpr> all = read_all(text, "fuzz.pddl");
    if (all.empty()) return 0;
    pddl::Domain domain = pddl::parse_domain(all[0]);
    if (all.size() < 2) return 0;
    pddl::Problem problem = pddl::parse_problem(all[1], domain);
    planner::Task task = planner::ground(domain, problem, {.max_candidates = 2'000});
    planner::SearchLimits limits;
    limits.max_states = 500;
    (void)planner::search(task, planner::SearchKind::optimal, limits);
    (void)planner::search(task, planner::SearchKind::fast, limits);
  } catch (const SyntaxError&) {
  } catch (const planner::GroundingLimit&) {
  }
  return 0;
}
