// sequencer/planner searches on blocksworld instance-1 ... instance-12: A* with LM-cut finds the
// optimal lengths of issue 8, the fast anytime search valid plans within 1.3x of them; an
// unsolvable problem is proved unsolvable by both. Lengths and validity only, never times.

#include <gtest/gtest.h>

#include <cmath>

#include "sequencer/planner/planner.hpp"
#include "sequencer/planner/validator.hpp"
#include "planner_test_support.hpp"

namespace fovea::seq::planner {
namespace {

PlanResult solve_instance(const std::string& file, SearchKind kind) {
  const pddl::Domain& d = test::blocks_domain();
  pddl::Problem p = pddl::read_problem_file(file, d);
  PlannerOptions o;
  o.kind = kind;
  o.time_limit = std::chrono::seconds(600);  // never the reason a test passes or fails
  PlanResult r = solve(d, p, o);
  if (r.status == PlanStatus::solved) {
    pddl::ValidationResult v = pddl::validate_plan(d, p, r.plan);
    EXPECT_TRUE(v.valid()) << v.reason;
  }
  return r;
}

class BlocksInstances : public ::testing::TestWithParam<int> {};

TEST_P(BlocksInstances, OptimalSearchFindsTheOptimalLength) {
  const int i = GetParam();
  PlanResult r = solve_instance(test::blocks_instance(i), SearchKind::optimal);
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  EXPECT_EQ(static_cast<int>(r.plan.size()), test::blocks_optimal_lengths()[i - 1]);
  EXPECT_EQ(r.stats.search, "astar-lmcut");
  EXPECT_LE(r.stats.h_init, static_cast<int>(r.plan.size()));  // admissible
  EXPECT_GT(r.stats.expanded, 0u);
}

TEST_P(BlocksInstances, FastSearchIsWithinOnePointThreeOfOptimal) {
  const int i = GetParam();
  PlanResult r = solve_instance(test::blocks_instance(i), SearchKind::fast);
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  const int optimal = test::blocks_optimal_lengths()[i - 1];
  EXPECT_LE(static_cast<double>(r.plan.size()), std::floor(1.3 * optimal)) << "optimal " << optimal;
  EXPECT_GE(static_cast<int>(r.plan.size()), optimal);
  EXPECT_LE(r.stats.lower_bound, optimal);
  EXPECT_GE(r.stats.first_plan_length, static_cast<int>(r.plan.size()));
}

INSTANTIATE_TEST_SUITE_P(Blocks, BlocksInstances, ::testing::Range(1, 13),
                         [](const auto& param_info) { return "instance" + std::to_string(param_info.param); });

TEST(Search, ProvesACycleOfTowersUnsolvable) {
  for (SearchKind kind : {SearchKind::optimal, SearchKind::fast}) {
    PlanResult r = solve_instance(test::blocks_file("unsolvable"), kind);
    EXPECT_EQ(r.status, PlanStatus::unsolvable);
    EXPECT_TRUE(r.plan.empty());
    EXPECT_NE(r.message.find("no plan exists"), std::string::npos) << r.message;
  }
}

TEST(Search, GoalThatAlreadyHoldsGivesTheEmptyPlan) {
  const pddl::Domain& d = test::blocks_domain();
  pddl::Problem p = pddl::ProblemBuilder(d).object("a", "block").init("clear", {"a"}).goal("clear", {"a"}).problem();
  for (SearchKind kind : {SearchKind::optimal, SearchKind::fast}) {
    PlanResult r = solve(d, p, {.kind = kind});
    EXPECT_EQ(r.status, PlanStatus::solved);
    EXPECT_TRUE(r.plan.empty());
  }
}

TEST(Search, StopsAtOnceForAStoppedTokenOrAnExpiredTimeLimit) {
  const pddl::Domain& d = test::blocks_domain();
  pddl::Problem p = pddl::read_problem_file(test::blocks_instance(12), d);
  std::stop_source stop;
  stop.request_stop();
  for (SearchKind kind : {SearchKind::optimal, SearchKind::fast}) {
    EXPECT_EQ(solve(d, p, {.kind = kind}, stop.get_token()).status, PlanStatus::cancelled);
    PlanResult r = solve(d, p, {.kind = kind, .time_limit = std::chrono::duration<double>(0)});
    EXPECT_EQ(r.status, PlanStatus::timeout);
    EXPECT_EQ(r.message, "time limit reached");
  }
  PlanResult r = solve(d, p, {.kind = SearchKind::optimal, .max_states = 10});
  EXPECT_EQ(r.status, PlanStatus::timeout);
  EXPECT_NE(r.message.find("state limit"), std::string::npos);
}

}  // namespace
}  // namespace fovea::seq::planner
