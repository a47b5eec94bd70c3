// `fovea plan` (tools/cmd_plan.cpp, DESIGN §13): the plan on stdout in PDDL names, statistics on
// `;` lines, exit 0 solved, 2 input error, 3 proved unsolvable, 4 time limit.

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "../cli/run_process.hpp"
#include "../cli/temp_dir.hpp"
#include "sequencer/planner/validator.hpp"
#include "planner_test_support.hpp"

namespace fovea::seq {
namespace {

using fovea::test::run_fovea;
using fovea::test::Streams;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(PlanCli, OptimalPlanAndStatistics) {
  auto r = run_fovea({"plan", test::blocks_file("domain"), test::blocks_instance(1), "--optimal"}, Streams::separate);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::vector<std::string> out = lines(r.out);
  size_t steps = 0;
  while (steps < out.size() && out[steps][0] == '(') ++steps;
  EXPECT_EQ(steps, 6u);
  const std::regex step(R"(\((pick-up|put-down|stack|unstack)( [a-d])+\))");
  for (size_t i = 0; i < steps; ++i) EXPECT_TRUE(std::regex_match(out[i], step)) << out[i];
  for (size_t i = steps; i < out.size(); ++i) EXPECT_EQ(out[i][0], ';') << out[i];
  for (const char* stat : {"; search: astar-lmcut", "; plan length: 6", "; expanded: ", "; generated: ", "; time: ",
                           "; h(init): "})
    EXPECT_NE(r.out.find(stat), std::string::npos) << stat;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(; time: [0-9]+\.[0-9]+ s)")));
  // The printed plan is valid when read back.
  const pddl::Domain& d = test::blocks_domain();
  pddl::Problem p = pddl::read_problem_file(test::blocks_instance(1), d);
  EXPECT_TRUE(pddl::validate_plan(d, p, pddl::parse_plan_text(r.out)).valid());
}

TEST(PlanCli, FastSearchIsTheDefault) {
  auto r = run_fovea({"plan", test::blocks_file("domain"), test::blocks_instance(5)}, Streams::separate);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("; search: gbfs-ff+wastar-ff"), std::string::npos);
  EXPECT_NE(r.out.find("; first plan length: "), std::string::npos);
}

TEST(PlanCli, UnsolvableExitsThree) {
  auto r = run_fovea({"plan", test::blocks_file("domain"), test::blocks_file("unsolvable")}, Streams::separate);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("; status: unsolvable"), std::string::npos);
  for (const std::string& l : lines(r.out)) EXPECT_EQ(l[0], ';') << "no plan lines: " << l;
}

TEST(PlanCli, TimeLimitExitsFour) {
  auto r = run_fovea({"plan", test::blocks_file("domain"), test::blocks_instance(12), "--optimal", "--time-limit",
                      "1e-9"},
                     Streams::separate);
  EXPECT_EQ(r.exit_code, 4) << r.out << r.err;
  EXPECT_NE(r.out.find("; status: timeout"), std::string::npos);
}

TEST(PlanCli, InputErrorsExitTwoWithTheirPlace) {
  fovea::test::TempDir dir("fovea-plan");
  const std::string bad = (dir.path() / "bad.pddl").string();
  std::ofstream(bad) << "(define (problem p) (:domain blocks)\n  (:objects a - block)\n  (:init (clear b))\n  (:goal (clear a)))\n";
  auto r = run_fovea({"plan", test::blocks_file("domain"), bad}, Streams::separate);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad + ":3:17: expected an object of the problem, found 'b'"), std::string::npos) << r.err;
  const std::string unsup = (dir.path() / "unsup.pddl").string();
  std::ofstream(unsup) << "(define (domain d)\n (:requirements :adl))\n";
  r = run_fovea({"plan", unsup, bad}, Streams::separate);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(unsup + ":2:17: unsupported feature: requirement :adl"), std::string::npos) << r.err;
  r = run_fovea({"plan", test::blocks_file("domain"), (dir.path() / "missing.pddl").string()}, Streams::separate);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot open the file"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace fovea::seq
