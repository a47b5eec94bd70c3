// (plan ...) with the real STRIPS planner (sequencer/planner/strips_service.hpp): the knowledge
// base is exported as a blocks-world problem, the job runs on its own thread, and its plan is
// spliced into the task net and carried out by stand-in manipulation skills that apply each
// action's effects to the knowledge base (issue 8, done-when 4). Deterministic: after the step
// that starts the job the test waits for it, so the next step's poll always sees the result.

#include <gtest/gtest.h>

#include "sequencer/agenda.hpp"
#include "sequencer/planner/strips_service.hpp"
#include "sequencer_test_support.hpp"

namespace fovea::seq {
namespace {

using planner::StripsPlannerService;

const pddl::Domain& blocks() {
  static const pddl::Domain d = pddl::read_domain_file(FOVEA_SOURCE_DIR "/tests/data/pddl/blocks/domain.pddl");
  return d;
}

// The arm Fovea does not have: an activation of pick-up / put-down / stack / unstack applies the
// PDDL action's effects to the knowledge base and answers grasp.done at the next step (and a
// say with speech.said).
class StandInArm {
 public:
  explicit StandInArm(KnowledgeBase& kb) : kb_(kb) {}
  std::vector<AgendaEvent> answer(const std::vector<AgendaCommand>& commands) {
    std::vector<AgendaEvent> out;
    for (const AgendaCommand& c : commands) {
      if (c.kind == AgendaCommand::Kind::activate && c.skill == "say")  // the voice, said at once
        out.push_back({"speech.said", {{"text", c.args.at(0).text}}, c.skill, c.call});
      const int a = c.kind == AgendaCommand::Kind::activate ? blocks().find_action(c.skill) : -1;
      if (a < 0) continue;
      const pddl::ActionSchema& act = blocks().actions[a];
      for (const pddl::Literal& l : act.effect) {
        SExpr fact = list({symbol(blocks().predicates[l.predicate].name)});
        for (const pddl::Term& t : l.args) fact.items.push_back(c.args.at(t.index));
        if (l.negated) kb_.retract(fact);
        else kb_.tell(fact);
      }
      out.push_back({"grasp.done", {{"action", c.skill}}, c.skill, c.call});
    }
    return out;
  }

 private:
  KnowledgeBase& kb_;
};

class RealPlanner : public ::testing::Test {
 protected:
  RealPlanner() {
    lib.load_text(test::kBoxesRap, "boxes.rap", test::repository_skills());
    for (const char* f : test::kStackFacts) kb.tell(read_one(f));
  }
  TaskNetLibrary lib;
  KnowledgeBase kb;
  StripsPlannerService service{blocks(), {.kind = planner::SearchKind::optimal}};
};

TEST_F(RealPlanner, BoxFromStackPlanIsSplicedAndExecutedByStandIns) {
  Agenda agenda(lib, test::repository_skills(), kb, &service);
  StandInArm arm(kb);
  const int id = agenda.add(read_one("(fetch-box a)"));
  std::string commands;
  std::vector<AgendaEvent> events;
  double t = 0;
  for (int i = 0; i < 20 && !agenda.idle(); ++i, t += 0.5) {
    std::vector<AgendaCommand> cs = agenda.step(t, std::exchange(events, {}));
    commands += test::commands_text(cs);
    events = arm.answer(cs);
    service.wait_all();  // the planning job ends before the next step polls it
  }
  ASSERT_EQ(agenda.state(id), TaskState::succeeded) << agenda.trace().str();
  EXPECT_EQ(commands, test::kBoxFromStackCommands);
  // The stand-ins carried the plan out: the world is what the plan promised.
  EXPECT_TRUE(kb.holds({read_one("(holding a)"), read_one("(ontable b)"), read_one("(ontable c)")}));
  EXPECT_FALSE(kb.holds({read_one("(on ?x ?y)")}));
  EXPECT_EQ(service.running(), 0u);
  test::expect_golden("box_from_stack_planner.trace", agenda.trace().str());
}

TEST_F(RealPlanner, ExportTakesTheDomainsPredicatesAndTypesTheObjects) {
  kb.tell(read_one("(color a red)"));  // not a domain predicate: left out
  kb.tell(read_one("(on Box-X c)"));   // spelling is folded for PDDL ...
  const pddl::Problem p = service.export_problem(read_one("(holding a)"), kb.snapshot());
  std::vector<std::string> objects, init;
  for (const pddl::Object& o : p.objects) objects.push_back(o.name + " - " + blocks().types[o.type].name);
  for (const pddl::GroundAtom& a : p.init) init.push_back(p.str(blocks(), a));
  EXPECT_EQ(objects, (std::vector<std::string>{"a - block", "b - block", "box-x - block", "c - block"}));
  EXPECT_EQ(init.size(), 6u);
  EXPECT_EQ(std::count(init.begin(), init.end(), "(on box-x c)"), 1);
  EXPECT_EQ(std::count(init.begin(), init.end(), "(handempty)"), 1);
  // ... and the plan names it as the knowledge base does.
  kb.retract(read_one("(clear c)"));
  kb.tell(read_one("(clear Box-X)"));
  const PlanTicket t = service.start(read_one("(holding Box-X)"), kb.snapshot(), 5);
  service.wait(t);
  std::optional<PlanResult> r = service.poll(t);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, PlanResult::Status::solved) << r->reason;
  ASSERT_EQ(r->steps.size(), 1u);
  EXPECT_EQ(r->steps[0].str(), "(unstack Box-X c)");
  EXPECT_FALSE(service.poll(t)) << "a ticket is spent once its result was returned";
}

TEST_F(RealPlanner, FailuresAreTaskFailuresWithTheReason) {
  lib.load_text(R"(
    (define-rap (two-hands) (method (task-net (plan (and (holding a) (holding b))))))
    (define-rap (either) (method (task-net (plan (or (holding a) (holding b))))))
    (define-rap (fly) (method (task-net (plan (flying a))))))",
                "fail.rap", test::repository_skills());
  Agenda agenda(lib, test::repository_skills(), kb, &service);
  const int two = agenda.add(read_one("(two-hands)"));
  const int either = agenda.add(read_one("(either)"));
  const int fly = agenda.add(read_one("(fly)"));
  agenda.step(0);
  service.wait_all();
  agenda.step(0.5);
  for (int id : {two, either, fly}) EXPECT_EQ(agenda.state(id), TaskState::failed);
  EXPECT_NE(agenda.reason(two).find("planner: unsolvable"), std::string::npos) << agenda.reason(two);
  EXPECT_NE(agenda.reason(either).find("planner: unsupported: goal (or (holding a) (holding b)) is not a conjunction"),
            std::string::npos)
      << agenda.reason(either);
  EXPECT_NE(agenda.reason(fly).find("planner: unsupported: goal predicate 'flying' is not in domain blocks"),
            std::string::npos)
      << agenda.reason(fly);
}

TEST_F(RealPlanner, HaltingWhilePlanningCancelsTheJob) {
  Agenda agenda(lib, test::repository_skills(), kb, &service);
  const int id = agenda.add(read_one("(fetch-box a)"));
  agenda.step(0);
  EXPECT_EQ(service.running(), 1u);
  agenda.cancel(id);
  agenda.step(0.5);
  EXPECT_EQ(agenda.state(id), TaskState::halted);
  EXPECT_EQ(service.running(), 0u);  // cancelled, its thread joined
}

}  // namespace
}  // namespace fovea::seq
