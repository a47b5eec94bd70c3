// sequencer/tasknet: figure 19 loads as written; every check names file:line:col.

#include "sequencer/tasknet.hpp"

#include <gtest/gtest.h>

#include "sequencer_test_support.hpp"

namespace fovea::seq {
namespace {

TEST(TaskNetLoad, Figure19AsWritten) {
  TaskNetLibrary lib;
  lib.load_text(test::kFigure19, "fig19.rap", test::repository_skills());
  const RapDef* r = lib.find("goto-object");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->params, std::vector<std::string>{"?objectid"});
  ASSERT_EQ(r->methods.size(), 1u);
  const Method& m = r->methods[0];
  EXPECT_EQ(m.context.size(), 1u);
  ASSERT_EQ(m.net.kind, TaskNode::Kind::sequence);
  ASSERT_EQ(m.net.children.size(), 3u);
  EXPECT_EQ(m.net.children[0].label, "t1");
  EXPECT_EQ(m.net.children[1].describe(), "(search-object ?type ?color => ?object)");
  EXPECT_EQ(m.net.children[1].result_var, "?object");
  EXPECT_FALSE(m.net.children[2].calls_rap);
  EXPECT_EQ(m.net.children[2].where.line, 3);
}

std::string load_error(const std::string& text) {
  TaskNetLibrary lib;
  SkillCatalog skills = test::repository_skills();
  skills.add(test::test_skill("act", 1));
  try {
    lib.load_text(text, "net.rap", skills);
  } catch (const SyntaxError& e) {
    EXPECT_TRUE(lib.raps().empty()) << "nothing is added on error";
    return e.what();
  }
  ADD_FAILURE() << "no error for " << text;
  return {};
}

TEST(TaskNetLoad, ChecksCallsAgainstSkillsAndRaps) {
  EXPECT_EQ(load_error("(define-rap (a ?x)\n  (method (task-net (grab ?x))))"),
            "net.rap:2:22: unknown skill or RAP 'grab': no define-rap of that name and no skills/*/grab.json");
  EXPECT_EQ(load_error("(define-rap (a ?x) (method (task-net (follow-object ?x ?x))))"),
            "net.rap:1:38: skill 'follow-object' takes 1 argument, given 2");
  EXPECT_EQ(load_error("(define-rap (a ?x) (method (task-net (b ?x ?x))))\n(define-rap (b ?y) (method (task-net (act ?y))))"),
            "net.rap:1:38: RAP 'b' takes 1 argument, given 2");
  EXPECT_EQ(load_error("(define-rap (a ?x) (method (task-net (follow-object ?x => ?r))))"),
            "net.rap:1:56: 'follow-object' returns no result to bind with =>");
  EXPECT_EQ(load_error("(define-rap (a ?x) (method (task-net (wait-for (object.gone ?x)))))"),
            "net.rap:1:49: wait-for: no declared skill emits event 'object.gone'");
  EXPECT_EQ(load_error("(define-rap (a ?x) (method (task-net (wait-for (object.reached ?x ?y)))))"),
            "net.rap:1:48: wait-for: event 'object.reached' has 1 payload field, the pattern gives 2 arguments");
  EXPECT_EQ(load_error("(define-rap (a ?x) (method (task-net (wait-for (object.reached ?x) :timout 3))))"),
            "net.rap:1:68: expected :timeout SECONDS (a number >= 0) at the end of (wait-for ...)");
  EXPECT_EQ(load_error("(define-rap (a ?x) (method (task-net (act ?z))))"),
            "net.rap:1:38: variable ?z is never bound in this method (not a parameter, in the context, or bound by => or wait-for)");
  EXPECT_EQ(load_error("(define-rap (a ?x) (method (task-net (sequence))))"), "net.rap:1:38: (sequence ...) needs at least one step");
  EXPECT_EQ(load_error("(define-rap (a ?x) (method (context (x ?x))))"), "net.rap:1:20: method 'method-1' has no (task-net ...)");
  EXPECT_EQ(load_error("(define-rap (a ?x))"), "net.rap:1:1: RAP 'a' has no (method ...)");
  EXPECT_EQ(load_error("(define-rap (a x) (method (task-net (act 1))))"), "net.rap:1:16: RAP parameters are ?variables, found x");
  EXPECT_EQ(load_error("(define-rap (say ?x) (method (task-net (act 1))))"),
            "net.rap:1:14: RAP 'say' has the name of a declared skill (" FOVEA_SOURCE_DIR "/skills/speech/say.json)");
  EXPECT_EQ(load_error("(define-rap (a) (method (task-net (act 1))))\n(define-rap (a) (method (task-net (act 2))))"),
            "net.rap:2:14: RAP 'a' is already defined at net.rap:1:1");
  EXPECT_EQ(load_error("(goto-object b1)"), "net.rap:1:1: expected (define-rap (name ?param ...) ...) at top level, found (goto-object b1)");
  EXPECT_EQ(load_error("(define-rap (a) (method (task-net (act 1)))"), "net.rap:1:1: '(' is never closed (end of input reached)");
}

TEST(TaskNetLoad, ForwardReferencesAndCleanupClauses) {
  TaskNetLibrary lib;
  SkillCatalog skills = test::repository_skills();
  skills.add(test::test_skill("act", 1));
  lib.load_text(R"(
    (define-rap (outer ?x) (method (task-net (parallel-or (inner ?x) (act 2) (cleanup (say "stopped"))))
                                   (cleanup (act 3))))
    (define-rap (inner ?y) (succeed (done ?y)) (method named (context (thing ?y)) (task-net (act ?y)))))",
                "net.rap", skills);
  const RapDef* outer = lib.find("outer");
  ASSERT_NE(outer, nullptr);
  EXPECT_EQ(outer->methods[0].net.cleanup.size(), 1u);
  EXPECT_EQ(outer->methods[0].cleanup.size(), 1u);
  EXPECT_TRUE(outer->methods[0].net.children[0].calls_rap);
  EXPECT_EQ(lib.find("inner")->methods[0].name, "named");
  EXPECT_EQ(lib.find("inner")->succeed.size(), 1u);
}

}  // namespace
}  // namespace fovea::seq
