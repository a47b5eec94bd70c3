// sequencer/planner PlannerJob: the asynchronous API of the task-net interpreter's `(plan ...)`:
// a problem built in memory from a knowledge base, poll until done, cancel, input errors.

#include <gtest/gtest.h>

#include "sequencer/planner/planner.hpp"
#include "planner_test_support.hpp"

namespace fovea::seq::planner {
namespace {

// The scenario: box1 at the bottom of a stack of three; the robot must hold box1.
pddl::Problem box_out_of_a_stack(const pddl::Domain& d) {
  pddl::ProblemBuilder b(d, "get-box");
  for (const char* box : {"box1", "box2", "box3"}) b.object(box, "block");
  b.init("ontable", {"box1"}).init("on", {"box2", "box1"}).init("on", {"box3", "box2"});
  b.init("clear", {"box3"}).init("handempty", {});
  b.goal("holding", {"box1"});
  return b.problem();
}

TEST(PlannerJob, PlansAProblemBuiltInMemory) {
  const pddl::Domain& d = test::blocks_domain();
  PlannerJob job(d, box_out_of_a_stack(d), {.kind = SearchKind::optimal});
  PlanResult r = job.wait();
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  // Box2 may go on the table or onto box3: both plans are optimal.
  ASSERT_EQ(r.plan.size(), 5u);
  EXPECT_EQ(r.plan[0].str(), "(unstack box3 box2)");
  EXPECT_EQ(r.plan[2].str(), "(unstack box2 box1)");
  EXPECT_EQ(r.plan[4].str(), "(pick-up box1)");
  std::optional<PlanResult> polled = job.poll();
  ASSERT_TRUE(polled.has_value());
  EXPECT_EQ(polled->plan, r.plan);
}

TEST(PlannerJob, CancelEndsALongSearch) {
  // Seven blocks in a cycle of towers: proving it unsolvable explores every state (seconds).
  const pddl::Domain& d = test::blocks_domain();
  pddl::ProblemBuilder b(d, "cycle");
  const std::vector<std::string> blocks{"a", "b", "c", "d", "e", "f", "g"};
  for (const auto& x : blocks) b.object(x, "block").init("ontable", {x}).init("clear", {x});
  b.init("handempty", {});
  for (size_t i = 0; i < blocks.size(); ++i) b.goal("on", {blocks[i], blocks[(i + 1) % blocks.size()]});
  PlannerJob job(d, b.problem(), {.kind = SearchKind::optimal, .time_limit = std::chrono::seconds(600)});
  job.cancel();
  PlanResult r = job.wait();
  EXPECT_EQ(r.status, PlanStatus::cancelled);
  EXPECT_TRUE(r.plan.empty());
}

TEST(PlannerJob, TextInputErrorsAndUnsupportedFeatures) {
  PlannerJob bad("(define (domain d) (:predicates (p))", "(define (problem x))");
  PlanResult r = bad.wait();
  EXPECT_EQ(r.status, PlanStatus::error);
  EXPECT_NE(r.message.find("domain.pddl:1:1:"), std::string::npos) << r.message;

  PlannerJob unsup("(define (domain d) (:requirements :strips :action-costs))", "");
  r = unsup.wait();
  EXPECT_EQ(r.status, PlanStatus::unsupported);
  EXPECT_NE(r.message.find("domain.pddl:1:43: unsupported feature: requirement :action-costs"), std::string::npos)
      << r.message;
}

TEST(PlannerJob, ReportsTheStatusAsAWord) {
  EXPECT_STREQ(to_string(PlanStatus::solved), "solved");
  EXPECT_STREQ(to_string(PlanStatus::unsolvable), "unsolvable");
  EXPECT_STREQ(to_string(PlanStatus::timeout), "timeout");
  EXPECT_STREQ(to_string(PlanStatus::unsupported), "unsupported");
}

}  // namespace
}  // namespace fovea::seq::planner
