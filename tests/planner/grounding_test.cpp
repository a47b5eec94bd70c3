// sequencer/planner grounding and plan validation: counts on small tasks, static and equality
// pruning, reachability, and the validator catching wrong plans with the first failing step.

#include <gtest/gtest.h>

#include "sequencer/planner/search.hpp"
#include "sequencer/planner/task.hpp"
#include "sequencer/planner/validator.hpp"
#include "planner_test_support.hpp"

namespace fovea::seq::planner {
namespace {

using pddl::Plan;
using pddl::ValidationResult;

const char* kRoads = R"((define (domain roads)
  (:requirements :strips :typing :equality :negative-preconditions)
  (:types place robot)
  (:predicates (road ?a ?b - place) (at ?r - robot ?p - place) (broken ?r - robot))
  (:action drive
    :parameters (?r - robot ?from ?to - place)
    :precondition (and (at ?r ?from) (road ?from ?to) (not (= ?from ?to)) (not (broken ?r)))
    :effect (and (at ?r ?to) (not (at ?r ?from)))))
)";

pddl::Problem roads_problem(const pddl::Domain& d, const std::string& goal) {
  return pddl::parse_problem_text(R"((define (problem trip) (:domain roads)
    (:objects p1 p2 p3 p4 - place r1 - robot)
    (:init (at r1 p1) (road p1 p2) (road p2 p3) (road p3 p3) (road p4 p1))
    (:goal )" + goal + "))",
                                  d, "trip.pddl");
}

TEST(Grounding, BlocksInstanceOneCounts) {
  const pddl::Domain& d = test::blocks_domain();
  Task t = ground(d, pddl::read_problem_file(test::blocks_instance(1), d));
  // 4 blocks: on 16 (on x x is reachable when deletes are ignored), ontable, clear, holding 4 each,
  // handempty; pick-up and put-down 4 each, stack and unstack 16 each.
  EXPECT_EQ(t.facts.size(), 29u);
  EXPECT_EQ(t.actions.size(), 40u);
  EXPECT_EQ(t.init.size(), 9u);
  EXPECT_EQ(t.goal.size(), 3u);
  EXPECT_TRUE(t.impossible.empty());
  EXPECT_EQ(t.words, 1);
  std::vector<uint64_t> s = t.initial_state();
  EXPECT_FALSE(t.is_goal(s.data()));
  int applicable = 0;
  for (int a = 0; a < static_cast<int>(t.actions.size()); ++a) applicable += t.applicable(s.data(), a);
  EXPECT_EQ(applicable, 4);  // pick up any of the four blocks
}

TEST(Grounding, PrunesStaticPredicatesEqualityAndUnreachableActions) {
  pddl::Domain d = pddl::parse_domain_text(kRoads, "roads.pddl");
  Task t = ground(d, roads_problem(d, "(at r1 p3)"));
  // Candidates after static and equality pruning: p1→p2, p2→p3, p4→p1 (p3→p3 fails (not (= ..))).
  // p4 is never reached, so p4→p1 goes; `broken` never holds, so (not (broken r1)) goes too.
  ASSERT_EQ(t.actions.size(), 2u);
  EXPECT_EQ(t.actions[0].step.str(), "(drive r1 p1 p2)");
  EXPECT_EQ(t.actions[1].step.str(), "(drive r1 p2 p3)");
  EXPECT_TRUE(t.actions[0].pre_false.empty());
  EXPECT_EQ(t.actions[0].pre.size(), 1u);
  EXPECT_EQ(t.facts, (std::vector<std::string>{"(at r1 p1)", "(at r1 p2)", "(at r1 p3)"}));
  SearchResult r = search(t, SearchKind::optimal);
  ASSERT_EQ(r.status, SearchStatus::solved);
  EXPECT_EQ(r.plan.size(), 2u);
}

TEST(Grounding, UnreachableOrStaticallyFalseGoalsAreImpossible) {
  pddl::Domain d = pddl::parse_domain_text(kRoads, "roads.pddl");
  Task unreachable = ground(d, roads_problem(d, "(at r1 p4)"));
  EXPECT_NE(unreachable.impossible.find("(at r1 p4) can never become true"), std::string::npos);
  EXPECT_EQ(search(unreachable, SearchKind::fast).status, SearchStatus::unsolvable);
  Task static_false = ground(d, roads_problem(d, "(road p3 p1)"));
  EXPECT_NE(static_false.impossible.find("static"), std::string::npos);
  Task negated = ground(d, roads_problem(d, "(and (not (at r1 p1)) (not (broken r1)))"));
  EXPECT_TRUE(negated.impossible.empty());
  EXPECT_EQ(negated.goal_false.size(), 1u);
  SearchResult r = search(negated, SearchKind::optimal);
  ASSERT_EQ(r.status, SearchStatus::solved);
  EXPECT_EQ(r.plan.size(), 1u);
}

TEST(Grounding, LimitStopsAnExplodingInstantiation) {
  pddl::Domain d = pddl::parse_domain_text(R"((define (domain wide) (:predicates (p ?a ?b ?c ?d ?e ?f))
    (:action a :parameters (?a ?b ?c ?d ?e ?f) :effect (p ?a ?b ?c ?d ?e ?f))))");
  pddl::Problem p = pddl::parse_problem_text(
      "(define (problem w) (:domain wide) (:objects o1 o2 o3 o4 o5 o6 o7 o8 o9 o10) (:goal (and)))", d);
  EXPECT_THROW(ground(d, p, {.max_candidates = 100'000}), GroundingLimit);
}

TEST(Validator, AcceptsAGoodPlanAndReportsTheFirstFailingStep) {
  const pddl::Domain& d = test::blocks_domain();
  pddl::Problem p = pddl::read_problem_file(test::blocks_instance(1), d);
  Plan good = pddl::parse_plan_text("(pick-up b) (stack b a) (pick-up c) (stack c b) (pick-up d) (stack d c)");
  EXPECT_TRUE(pddl::validate_plan(d, p, good).valid());

  ValidationResult v = pddl::validate_plan(d, p, pddl::parse_plan_text("(pick-up b) (stack b a) (stack c b)"));
  EXPECT_EQ(v.failure, ValidationResult::Failure::precondition);
  EXPECT_EQ(v.step, 2u);
  EXPECT_EQ(v.reason, "step 3 (stack c b): precondition (holding c) is false");

  v = pddl::validate_plan(d, p, pddl::parse_plan_text("(pick-up b) (stack b a)"));
  EXPECT_EQ(v.failure, ValidationResult::Failure::goal);
  EXPECT_EQ(v.step, 2u);
  EXPECT_EQ(v.reason, "after the plan, goal (on d c) is false");

  v = pddl::validate_plan(d, p, pddl::parse_plan_text("(pick-up b) (fly b)"));
  EXPECT_EQ(v.failure, ValidationResult::Failure::unknown_action);
  EXPECT_EQ(v.step, 1u);
  v = pddl::validate_plan(d, p, pddl::parse_plan_text("(pick-up e)"));
  EXPECT_EQ(v.failure, ValidationResult::Failure::bad_arguments);
  EXPECT_EQ(v.reason, "step 1 (pick-up e): unknown object 'e'");
  v = pddl::validate_plan(d, p, pddl::parse_plan_text("(stack a)"));
  EXPECT_EQ(v.failure, ValidationResult::Failure::bad_arguments);
}

TEST(Validator, ChecksNegativePreconditionsAndEquality) {
  pddl::Domain d = pddl::parse_domain_text(kRoads, "roads.pddl");
  pddl::Problem p = roads_problem(d, "(at r1 p3)");
  EXPECT_TRUE(pddl::validate_plan(d, p, pddl::parse_plan_text("(drive r1 p1 p2) (drive r1 p2 p3)")).valid());
  ValidationResult v = pddl::validate_plan(d, p, pddl::parse_plan_text("(drive r1 p1 p2) (drive r1 p2 p3) (drive r1 p3 p3)"));
  EXPECT_EQ(v.reason, "step 3 (drive r1 p3 p3): precondition (not (= p3 p3)) is false");
}

TEST(ActionElimination, DropsStepsTheGoalDoesNotNeed) {
  const pddl::Domain& d = test::blocks_domain();
  pddl::Problem p = pddl::read_problem_file(test::blocks_instance(1), d);
  Task t = ground(d, p);
  auto id = [&](const std::string& step) {
    for (int a = 0; a < static_cast<int>(t.actions.size()); ++a)
      if (t.actions[a].step.str() == step) return a;
    ADD_FAILURE() << step;
    return 0;
  };
  std::vector<int> plan;
  for (const char* s : {"(pick-up a)", "(put-down a)", "(pick-up b)", "(stack b a)", "(pick-up c)", "(stack c b)",
                        "(pick-up d)", "(stack d c)"})
    plan.push_back(id(s));
  std::vector<int> shorter = eliminate_redundant_actions(t, plan);
  EXPECT_EQ(shorter, std::vector<int>(plan.begin() + 2, plan.end()));
}

}  // namespace
}  // namespace fovea::seq::planner
