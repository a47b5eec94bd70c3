// sequencer/agenda with the repository's skills: the paper's figure 19 goto-object run against
// scripted vision events, and a (plan ...) net that gets a box out of a stack with a scripted
// planner (issue 8, done-when 4: the trace shows the spliced steps). Both traces are golden files.

#include <gtest/gtest.h>

#include "sequencer/agenda.hpp"
#include "sequencer_test_support.hpp"

namespace fovea::seq {
namespace {

AgendaEvent ev(const char* name, json payload) { return {name, std::move(payload), "", 0}; }

class Figure19 : public ::testing::Test {
 protected:
  Figure19() {
    lib.load_text(test::kFigure19, "fig19.rap", test::repository_skills());
    kb.tell(read_one("(object ball b1 red 0.4)"));
    id = agenda.add(read_one("(goto-object b1)"));
  }
  TaskNetLibrary lib;
  KnowledgeBase kb;
  Agenda agenda{lib, test::repository_skills(), kb};  // keeps references; the library is filled above
  int id = 0;
};

TEST_F(Figure19, GotoObjectRunsWithScriptedSkillEvents) {
  std::string commands;
  auto tick = [&](double now, std::vector<AgendaEvent> events) {
    commands += test::commands_text(agenda.step(now, events));
  };
  tick(0.0, {});
  tick(0.5, {ev("object.found", {{"id", "b1"}})});  // not an event of follow-object: ignored
  tick(4.2, {ev("object.reached", {{"id", "b1"}})});
  tick(4.3, {});
  tick(5.0, {ev("search.finished", {{"ids", {"b1", "b9"}}})});
  tick(7.5, {ev("goal.reached", {{"id", "b1"}})});
  EXPECT_EQ(agenda.state(id), TaskState::succeeded);
  EXPECT_EQ(commands,
            "activate call=1 (follow-object b1)\n"
            "deactivate call=1 follow-object\n"
            "activate call=2 (search-object ball red)\n"
            "deactivate call=2 search-object\n"
            "activate call=3 (move-to-object-blind b1 0.4)\n"
            "deactivate call=3 move-to-object-blind\n");
  test::expect_golden("goto_object.trace", agenda.trace().str());
}

TEST_F(Figure19, ObjectLostFailsTheRapWithTheEvent) {
  agenda.step(0, {});
  agenda.step(2, {ev("object.lost", {{"id", "b1"}})});
  EXPECT_EQ(agenda.state(id), TaskState::failed);
  EXPECT_EQ(agenda.reason(id), "no other method applies; method-1: object.lost {\"id\":\"b1\"}");
}

// A stack c on b on a... the box to fetch is at the bottom: the planner must clear it first.
class BoxFromStack : public ::testing::Test {
 protected:
  BoxFromStack() {
    lib.load_text(test::kBoxesRap, "boxes.rap", test::repository_skills());
    for (const char* f : test::kStackFacts) kb.tell(read_one(f));
  }
  TaskNetLibrary lib;
  KnowledgeBase kb;
  test::ScriptedPlanner planner;
};

std::vector<SExpr> steps(std::initializer_list<const char*> texts) {
  std::vector<SExpr> out;
  for (const char* t : texts) out.push_back(read_one(t));
  return out;
}

TEST_F(BoxFromStack, PlanIsSplicedAndExecuted) {
  planner.scripts["(holding a)"] = {
      {PlanResult::Status::solved,
       steps({"(unstack c b)", "(put-down c)", "(unstack b a)", "(put-down b)", "(pick-up a)"}), ""},
      1};
  Agenda agenda(lib, test::repository_skills(), kb, &planner);
  const int id = agenda.add(read_one("(fetch-box a)"));
  std::string commands;
  double t = 0;
  auto tick = [&](std::vector<AgendaEvent> events) {
    commands += test::commands_text(agenda.step(t, events));
    t += 0.5;
  };
  tick({});  // plan started
  tick({});  // still planning (one poll of delay)
  tick({});  // solved: spliced, first step activated
  for (const char* action : {"unstack", "put-down", "unstack", "put-down", "pick-up"})
    tick({ev("grasp.done", {{"action", action}})});
  tick({ev("speech.said", {{"text", "I have the box"}})});  // the closing (say ...)
  EXPECT_EQ(agenda.state(id), TaskState::succeeded) << agenda.trace().str();
  EXPECT_EQ(commands, test::kBoxFromStackCommands);
  EXPECT_EQ(planner.log, (std::vector<std::string>{"start 1 (holding a) limit 5", "result 1 solved"}));
  EXPECT_NE(planner.last_snapshot.str().find("(on b a)\n(on c b)\n"), std::string::npos) << planner.last_snapshot.str();
  test::expect_golden("box_from_stack.trace", agenda.trace().str());
}

TEST_F(BoxFromStack, PlanStepsMayCallRaps) {
  // A step may name a RAP: unstack-box wraps the stand-in skill and updates the facts.
  planner.scripts["(holding b)"] = {{PlanResult::Status::solved, steps({"(unstack-box c b)"}), ""}, 0};
  Agenda agenda(lib, test::repository_skills(), kb, &planner);
  const int id = agenda.add(read_one("(fetch-box b)"));
  agenda.step(0);
  EXPECT_EQ(test::commands_text(agenda.step(1)), "activate call=1 (unstack c b)\n");
  agenda.step(2, {ev("grasp.done", {{"action", "unstack"}})});
  agenda.step(3, {ev("speech.said", {{"text", "I have the box"}})});
  EXPECT_EQ(agenda.state(id), TaskState::succeeded) << agenda.trace().str();
  EXPECT_TRUE(kb.holds({read_one("(holding c)")}));
  EXPECT_FALSE(kb.holds({read_one("(on c b)")}));
}

TEST_F(BoxFromStack, PlannerFailuresAreTaskFailuresWithTheReason) {
  planner.scripts["(holding a)"] = {{PlanResult::Status::unsolvable, {}, "goal unreachable from the initial state"}, 0};
  planner.scripts["(holding b)"] = {{PlanResult::Status::unsupported, {}, "requirement :conditional-effects"}, 0};
  planner.scripts["(holding c)"] = {{PlanResult::Status::solved, steps({"(fly c)"}), ""}, 0};
  Agenda agenda(lib, test::repository_skills(), kb, &planner);
  const int a = agenda.add(read_one("(fetch-box a)"));
  const int b = agenda.add(read_one("(fetch-box b)"));
  const int c = agenda.add(read_one("(fetch-box c)"));
  agenda.step(0);
  EXPECT_TRUE(agenda.step(1).empty());
  auto failure = [&](const char* goal) {
    auto lines = agenda.trace().lines_containing(std::string("get (plan ") + goal + ") -- ");
    return lines.size() == 1 ? lines[0].substr(lines[0].find(" -- ") + 4) : "no single failure line";
  };
  EXPECT_EQ(failure("(holding a)"), "planner: unsolvable: goal unreachable from the initial state");
  EXPECT_EQ(failure("(holding b)"), "planner: unsupported: requirement :conditional-effects");
  EXPECT_EQ(failure("(holding c)"),
            "plan step 1 (fly c): unknown skill or RAP 'fly': no define-rap of that name and no skills/*/fly.json");
  for (int id : {a, b, c}) EXPECT_EQ(agenda.state(id), TaskState::failed);
}

TEST_F(BoxFromStack, TimeLimitOnTheVirtualClockCancelsThePlanner) {
  planner.scripts["(holding a)"] = {{PlanResult::Status::solved, steps({"(pick-up a)"}), ""}, 1000};
  Agenda agenda(lib, test::repository_skills(), kb, &planner);
  const int id = agenda.add(read_one("(fetch-box a)"));
  agenda.step(0);
  agenda.step(4.9);
  EXPECT_EQ(agenda.state(id), TaskState::running);
  agenda.step(5.0);
  EXPECT_EQ(agenda.state(id), TaskState::failed);
  EXPECT_EQ(agenda.trace().lines_containing("failed    #3")[0],
            "   5.000 failed    #3     get (plan (holding a)) -- planner: timeout: no plan within 5 s");
  EXPECT_EQ(planner.log.back(), "cancel 1");
}

TEST_F(BoxFromStack, HaltingWhilePlanningCancelsTheJob) {
  planner.scripts["(holding a)"] = {{PlanResult::Status::solved, steps({"(pick-up a)"}), ""}, 1000};
  Agenda agenda(lib, test::repository_skills(), kb, &planner);
  const int id = agenda.add(read_one("(fetch-box a)"));
  agenda.step(0);
  agenda.cancel(id);
  agenda.step(1);
  EXPECT_EQ(agenda.state(id), TaskState::halted);
  EXPECT_EQ(planner.log.back(), "cancel 1");
}

TEST_F(BoxFromStack, WithoutAPlannerServiceThePlanStepFails) {
  Agenda agenda(lib, test::repository_skills(), kb);
  const int id = agenda.add(read_one("(fetch-box a)"));
  agenda.step(0);
  EXPECT_EQ(agenda.state(id), TaskState::failed);
  EXPECT_NE(agenda.reason(id).find("no planner service"), std::string::npos);
}

}  // namespace
}  // namespace fovea::seq
