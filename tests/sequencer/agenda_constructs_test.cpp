// sequencer/agenda: each ordering construct as a tick-by-tick trace on a virtual clock
// (issue 8, done-when 1): sequence, try-in-order, parallel, parallel-or with the loser's clean-up,
// wait-for with timeout, method selection by context, failure falling through to the next
// method, the succeed test, cancellation, and replay.

#include "sequencer/agenda.hpp"

#include <gtest/gtest.h>

#include "sequencer_test_support.hpp"

namespace fovea::seq {
namespace {

using test::done;
using test::failed;

class AgendaConstructs : public ::testing::Test {
 protected:
  AgendaConstructs() {
    for (const char* s : {"a", "b", "c", "d"}) skills.add(test::test_skill(s, 1, true));
  }
  void load(const std::string& text) { lib.load_text(text, "test.rap", skills); }
  Agenda& agenda() {
    if (!agenda_) agenda_ = std::make_unique<Agenda>(lib, skills, kb);
    return *agenda_;
  }
  std::string tick(double now, std::vector<AgendaEvent> events = {}) {
    return test::commands_text(agenda().step(now, events));
  }
  int add(const char* call) { return agenda().add(read_one(call)); }

  SkillCatalog skills;
  TaskNetLibrary lib;
  KnowledgeBase kb;
  std::unique_ptr<Agenda> agenda_;
};

TEST_F(AgendaConstructs, SequenceRunsStepsInOrderAndPassesResults) {
  load("(define-rap (three ?x) (method (task-net (sequence (s1 (a ?x => ?r)) (s2 (b ?r)) (s3 (c ?x))))))");
  const int id = add("(three 7)");
  EXPECT_EQ(tick(0), "activate call=1 (a 7)\n");
  EXPECT_EQ(tick(1), "");
  EXPECT_EQ(tick(2, {done("a", "red")}), "deactivate call=1 a\nactivate call=2 (b red)\n");
  EXPECT_EQ(tick(3, {done("b")}), "deactivate call=2 b\nactivate call=3 (c 7)\n");
  EXPECT_EQ(agenda().state(id), TaskState::running);
  EXPECT_EQ(tick(4, {done("c")}), "deactivate call=3 c\n");
  EXPECT_EQ(agenda().state(id), TaskState::succeeded);
  EXPECT_TRUE(agenda().idle());
  EXPECT_EQ(agenda().trace().str(),
            "   0.000 pending   #1 (three 7)\n"
            "   0.000 running   #1 (three 7)\n"
            "   0.000 method    #1 method-1 -- ?x=7\n"
            "   0.000 running   #2   sequence\n"
            "   0.000 running   #3     s1 (a 7 => ?r)\n"
            "   0.000 command   activate call=1 (a 7)\n"
            "   2.000 event     a.done {\"value\":\"red\"}\n"
            "   2.000 succeeded #3     s1 (a 7 => ?r) ?r=red\n"
            "   2.000 command   deactivate call=1 a\n"
            "   2.000 running   #4     s2 (b red)\n"
            "   2.000 command   activate call=2 (b red)\n"
            "   3.000 event     b.done {\"value\":null}\n"
            "   3.000 succeeded #4     s2 (b red)\n"
            "   3.000 command   deactivate call=2 b\n"
            "   3.000 running   #5     s3 (c 7)\n"
            "   3.000 command   activate call=3 (c 7)\n"
            "   4.000 event     c.done {\"value\":null}\n"
            "   4.000 succeeded #5     s3 (c 7)\n"
            "   4.000 command   deactivate call=3 c\n"
            "   4.000 succeeded #2   sequence\n"
            "   4.000 succeeded #1 (three 7)\n");
}

TEST_F(AgendaConstructs, SequenceFailsAtTheFirstFailingStep) {
  load("(define-rap (two) (method (task-net (sequence (a 1) (b 2)))))");
  const int id = add("(two)");
  tick(0);
  EXPECT_EQ(tick(1, {failed("a", "blocked")}), "deactivate call=1 a\n");
  EXPECT_EQ(agenda().state(id), TaskState::failed);
  EXPECT_EQ(agenda().reason(id), "no other method applies; method-1: a.failed {\"reason\":\"blocked\"}");
}

TEST_F(AgendaConstructs, TryInOrderFirstFailsSecondSucceeds) {
  load("(define-rap (either) (method (task-net (try-in-order (first (a 1)) (second (b 2)) (third (c 3))))))");
  const int id = add("(either)");
  EXPECT_EQ(tick(0), "activate call=1 (a 1)\n");
  EXPECT_EQ(tick(1, {failed("a", "no way")}), "deactivate call=1 a\nactivate call=2 (b 2)\n");
  EXPECT_EQ(tick(2, {done("b")}), "deactivate call=2 b\n");
  EXPECT_EQ(agenda().state(id), TaskState::succeeded);
  EXPECT_EQ(agenda().trace().lines_containing("third").size(), 0u) << "the third alternative never starts";
  EXPECT_EQ(agenda().trace().lines_containing("#3"),
            (std::vector<std::string>{"   0.000 running   #3     first (a 1)",
                                      "   1.000 failed    #3     first (a 1) -- a.failed {\"reason\":\"no way\"}"}));
}

TEST_F(AgendaConstructs, TryInOrderFailsWhenEveryAlternativeFails) {
  load("(define-rap (either) (method (task-net (try-in-order (a 1) (b 2)))))");
  const int id = add("(either)");
  tick(0);
  tick(1, {failed("a", "x")});
  tick(2, {failed("b", "y")});
  EXPECT_EQ(agenda().state(id), TaskState::failed);
  EXPECT_NE(agenda().reason(id).find("every alternative failed; last: b.failed {\"reason\":\"y\"}"), std::string::npos);
}

TEST_F(AgendaConstructs, ParallelNeedsEveryBranch) {
  load("(define-rap (both) (method (task-net (sequence (parallel (a 1) (b 2)) (c 3)))))");
  const int id = add("(both)");
  EXPECT_EQ(tick(0), "activate call=1 (a 1)\nactivate call=2 (b 2)\n");
  EXPECT_EQ(tick(1, {done("b")}), "deactivate call=2 b\n");
  EXPECT_EQ(tick(2), "");
  EXPECT_EQ(tick(3, {done("a")}), "deactivate call=1 a\nactivate call=3 (c 3)\n");
  tick(4, {done("c")});
  EXPECT_EQ(agenda().state(id), TaskState::succeeded);
}

TEST_F(AgendaConstructs, ParallelFailureHaltsTheOtherBranches) {
  load("(define-rap (both) (method (task-net (parallel (a 1) (b 2)))))");
  const int id = add("(both)");
  tick(0);
  EXPECT_EQ(tick(1, {failed("b", "jammed")}), "deactivate call=2 b\ndeactivate call=1 a\n");
  EXPECT_EQ(agenda().state(id), TaskState::failed);
  EXPECT_EQ(agenda().trace().lines_containing("#3"),
            (std::vector<std::string>{"   0.000 running   #3     (a 1)", "   1.000 halting   #3     (a 1)",
                                      "   1.000 halted    #3     (a 1)"}));
}

TEST_F(AgendaConstructs, ParallelOrHaltsTheLoserAndRunsItsCleanupBeforeTheParentContinues) {
  load(R"((define-rap (race) (method (task-net
       (sequence (parallel-or (fast (a 1))
                              (slow (sequence (b 2) (cleanup (c 9)))))
                 (after (d 4)))))))");
  const int id = add("(race)");
  EXPECT_EQ(tick(0), "activate call=1 (a 1)\nactivate call=2 (b 2)\n");
  // a wins: b's branch is halted, its clean-up (c 9) starts; `after` must wait for it.
  EXPECT_EQ(tick(1, {done("a")}), "deactivate call=1 a\ndeactivate call=2 b\nactivate call=3 (c 9)\n");
  EXPECT_EQ(tick(2), "");  // halting takes several steps while the clean-up runs
  EXPECT_EQ(tick(3, {done("c")}), "deactivate call=3 c\nactivate call=4 (d 4)\n");
  tick(4, {done("d")});
  EXPECT_EQ(agenda().state(id), TaskState::succeeded);
  const std::string t = agenda().trace().str();
  EXPECT_NE(t.find("   1.000 halting   #5       slow sequence\n"
                   "   1.000 halting   #6         (b 2)\n"
                   "   1.000 halted    #6         (b 2)\n"
                   "   1.000 command   deactivate call=2 b\n"
                   "   1.000 running   #7         cleanup sequence\n"
                   "   1.000 running   #8           (c 9)\n"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("   3.000 halted    #5       slow sequence\n"
                   "   3.000 succeeded #3     parallel-or\n"
                   "   3.000 running   #9     after (d 4)\n"),
            std::string::npos)
      << t;
}

TEST_F(AgendaConstructs, ParallelOrFailsOnlyWhenEveryBranchFails) {
  load("(define-rap (race) (method (task-net (parallel-or (a 1) (b 2)))))");
  const int id = add("(race)");
  tick(0);
  tick(1, {failed("a", "x")});
  EXPECT_EQ(agenda().state(id), TaskState::running);
  tick(2, {failed("b", "y")});
  EXPECT_EQ(agenda().state(id), TaskState::failed);
}

TEST_F(AgendaConstructs, WaitForMatchesThePatternOrTimesOut) {
  load(R"((define-rap (watch) (method (task-net (sequence (wait-for (a.note 7) :timeout 2) (b 1))))
          (method (task-net (sequence (wait-for (a.note ?v) :timeout 10) (c ?v))))))");
  const int id = add("(watch)");
  EXPECT_EQ(tick(0), "");
  EXPECT_EQ(tick(1, {{"a.note", {{"value", 5}}, "", 0}}), "") << "5 does not match 7";
  EXPECT_EQ(tick(1.5), "");
  // Timed out at 2 s: method-1 fails, method-2 waits for any note and passes the value on.
  EXPECT_EQ(tick(2), "");
  EXPECT_EQ(agenda().trace().lines_containing("failed    #3")[0],
            "   2.000 failed    #3     (wait-for (a.note 7)) -- timeout: no (a.note 7) within 2 s");
  EXPECT_EQ(tick(3, {{"a.note", {{"value", 42}}, "", 0}}), "activate call=1 (c 42)\n");
  tick(4, {done("c")});
  EXPECT_EQ(agenda().state(id), TaskState::succeeded);
}

TEST_F(AgendaConstructs, MethodIsChosenByContext) {
  kb.define_frame("ball");
  kb.define_frame("box");
  kb.define_frame("b1", "ball");
  kb.set_slot("b1", "color", symbol("red"));
  kb.define_frame("x2", "box");
  kb.set_slot("x2", "color", symbol("blue"));
  load(R"((define-rap (fetch ?color)
            (method by-ball (context (isa ?o ball) (color ?o ?color)) (task-net (a ?o)))
            (method by-box (context (isa ?o box) (color ?o ?color)) (task-net (b ?o)))))");
  add("(fetch blue)");
  add("(fetch red)");
  const int green = add("(fetch green)");
  EXPECT_EQ(tick(0), "activate call=1 (b x2)\nactivate call=2 (a b1)\n");
  EXPECT_EQ(agenda().state(green), TaskState::failed);
  EXPECT_EQ(agenda().reason(green), "no method's context matches");
  EXPECT_EQ(agenda().trace().lines_containing("method  ")[0], "   0.000 method    #1 by-box -- ?color=blue ?o=x2");
}

TEST_F(AgendaConstructs, FailedMethodFallsThroughToTheNextApplicableOne) {
  kb.tell(read_one("(road open)"));
  load(R"((define-rap (get ?x)
            (method drive (context (road open)) (task-net (a ?x)))
            (method fly (context (weather fine)) (task-net (b ?x)))
            (method walk (task-net (c ?x)))))");
  const int id = add("(get home)");
  EXPECT_EQ(tick(0), "activate call=1 (a home)\n");
  // drive fails; fly does not apply (no fine weather); walk runs.
  EXPECT_EQ(tick(1, {failed("a", "traffic")}), "deactivate call=1 a\nactivate call=2 (c home)\n");
  EXPECT_EQ(tick(2, {failed("c", "tired")}), "deactivate call=2 c\n");
  EXPECT_EQ(agenda().state(id), TaskState::failed);
  EXPECT_EQ(agenda().reason(id),
            "no other method applies; drive: a.failed {\"reason\":\"traffic\"}; walk: c.failed {\"reason\":\"tired\"}");
}

TEST_F(AgendaConstructs, SucceedTestIsCheckedBeforeAndAfter) {
  kb.tell(read_one("(at dock)"));
  load(R"((define-rap (goto ?p) (succeed (at ?p))
            (method quick (task-net (a ?p)))
            (method sure (task-net (sequence (b ?p) (tell (at ?p)))))))");
  const int there = add("(goto dock)");
  const int away = add("(goto hall)");
  EXPECT_EQ(tick(0), "activate call=1 (a hall)\n");
  EXPECT_EQ(agenda().state(there), TaskState::succeeded);
  EXPECT_EQ(agenda().reason(there), "succeed test already true");
  // quick "succeeds" but (at hall) is still false: that counts as a failure, so sure runs.
  EXPECT_EQ(tick(1, {done("a")}), "deactivate call=1 a\nactivate call=2 (b hall)\n");
  tick(2, {done("b")});
  EXPECT_EQ(agenda().state(away), TaskState::succeeded);
  EXPECT_TRUE(kb.holds({read_one("(at hall)")}));
}

TEST_F(AgendaConstructs, CancelHaltsTheBranchAndRunsTheMethodCleanup) {
  load(R"((define-rap (work) (method (task-net (parallel (a 1) (b 2))) (cleanup (c 0)))))");
  const int id = add("(work)");
  tick(0);
  agenda().cancel(id);
  EXPECT_EQ(tick(1), "deactivate call=1 a\ndeactivate call=2 b\nactivate call=3 (c 0)\n");
  EXPECT_EQ(agenda().state(id), TaskState::halting);
  EXPECT_EQ(tick(2, {done("c")}), "deactivate call=3 c\n");
  EXPECT_EQ(agenda().state(id), TaskState::halted);
}

TEST_F(AgendaConstructs, EntriesAreChecked) {
  load("(define-rap (work ?x) (method (task-net (a ?x))))");
  EXPECT_THROW(add("(work)"), SyntaxError);
  EXPECT_THROW(add("(unknown 1)"), SyntaxError);
  EXPECT_THROW(add("(work ?y)"), SyntaxError);
  EXPECT_NO_THROW(add("(a 3)"));  // a skill on its own is an entry too
}

TEST_F(AgendaConstructs, ARapCallingItselfWithoutWaitingFailsInsteadOfRecursingForever) {
  load("(define-rap (loop) (method one (task-net (loop))) (method two (task-net (sequence (loop)))))");
  const int id = add("(loop)");
  EXPECT_EQ(tick(0), "");
  EXPECT_EQ(agenda().state(id), TaskState::failed);
  EXPECT_EQ(agenda().trace().lines_containing("nested deeper than 100").size() > 0, true);
  EXPECT_LT(agenda().trace().entries().size(), 200000u);
}

TEST_F(AgendaConstructs, ReplayingTheInputsGivesTheSameTrace) {
  load(R"((define-rap (race) (method (task-net
       (sequence (parallel-or (a 1) (sequence (b 2) (cleanup (c 9)))) (wait-for (d.note ?v) :timeout 3) (d ?v))))))");
  add("(race)");
  std::vector<AgendaCommand> first;
  auto run = [&](double now, std::vector<AgendaEvent> ev) {
    auto c = agenda().step(now, ev);
    first.insert(first.end(), c.begin(), c.end());
  };
  run(0, {});
  run(1, {done("a")});
  run(2, {done("c"), {"d.note", {{"value", "x"}}, "", 0}});
  run(3, {{"d.note", {{"value", "y"}}, "", 0}});
  run(7, {});
  add("(race)");
  run(8, {done("b")});
  const std::string trace = agenda().trace().str();

  Agenda again(lib, skills, kb);
  const std::vector<AgendaCommand> second = again.replay(agenda().inputs());
  EXPECT_EQ(again.trace().str(), trace);
  EXPECT_EQ(test::commands_text(second), test::commands_text(first));
  EXPECT_GT(trace.size(), 1000u);
}

}  // namespace
}  // namespace fovea::seq
