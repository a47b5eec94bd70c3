// sequencer/planner PDDL parser: the blocks domain, case folding, errors with file:line:col and
// what was expected, unsupported features reported as such at their place.

#include <gtest/gtest.h>

#include "sequencer/planner/pddl.hpp"
#include "planner_test_support.hpp"

namespace fovea::seq::pddl {
namespace {

// Line and column (1-based) of the first `needle` in `text`.
std::pair<int, int> where(std::string_view text, std::string_view needle) {
  size_t at = text.find(needle);
  EXPECT_NE(at, std::string_view::npos) << needle;
  int line = 1, col = 1;
  for (size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

const char* kDomain = R"((define (domain Shop)
  (:requirements :strips :typing :equality :negative-preconditions)
  (:types box - item item place)
  (:constants home - place)
  (:predicates (at ?i - item ?p - place) (held ?i - item) (free))
  (:action Take
    :parameters (?i - item ?p - place)
    :precondition (and (at ?i ?p) (free) (not (held ?i)) (not (= ?p home)))
    :effect (and (held ?i) (not (at ?i ?p)) (not (free)))))
)";

TEST(PddlParser, ReadsTheBlocksDomain) {
  const Domain& d = test::blocks_domain();
  EXPECT_EQ(d.name, "blocks");
  ASSERT_EQ(d.types.size(), 2u);
  EXPECT_EQ(d.types[1].name, "block");
  EXPECT_EQ(d.predicates.size(), 5u);
  ASSERT_EQ(d.actions.size(), 4u);
  const ActionSchema& stack = d.actions[d.find_action("stack")];
  EXPECT_EQ(stack.parameters.size(), 2u);
  EXPECT_EQ(stack.precondition.size(), 2u);
  EXPECT_EQ(stack.effect.size(), 5u);
  EXPECT_EQ(stack.effect[0].negated, true);
  EXPECT_EQ(stack.where.line, 32);
}

TEST(PddlParser, FoldsCaseAndReadsTypesConstantsEqualityAndNegation) {
  Domain d = parse_domain_text(kDomain, "shop.pddl");
  EXPECT_EQ(d.name, "shop");
  int box = d.find_type("box"), item = d.find_type("item"), place = d.find_type("place");
  ASSERT_GE(box, 0);
  EXPECT_TRUE(d.is_subtype(box, item));
  EXPECT_FALSE(d.is_subtype(item, box));
  EXPECT_TRUE(d.is_subtype(place, 0));
  ASSERT_EQ(d.constants.size(), 1u);
  EXPECT_EQ(d.constants[0].type, place);
  const ActionSchema& take = d.actions.at(0);
  EXPECT_EQ(take.name, "take");
  ASSERT_EQ(take.precondition.size(), 4u);
  EXPECT_TRUE(take.precondition[2].negated);
  EXPECT_TRUE(take.precondition[3].equality);
  EXPECT_TRUE(take.precondition[3].negated);
  EXPECT_EQ(take.precondition[3].args[1].kind, Term::Kind::constant);
  Problem p = parse_problem_text(R"((define (problem P1) (:domain SHOP)
    (:objects B1 - box Shelf - place)
    (:init (AT b1 shelf) (free) (free))
    (:goal (and (held B1) (not (at b1 shelf))))))",
                                 d, "p1.pddl");
  ASSERT_EQ(p.objects.size(), 3u);  // the constant first
  EXPECT_EQ(p.objects[0].name, "home");
  EXPECT_EQ(p.objects[1].name, "b1");
  EXPECT_EQ(p.init.size(), 2u);     // duplicates merged
  ASSERT_EQ(p.goal.size(), 2u);
  EXPECT_TRUE(p.goal[1].negated);
  EXPECT_EQ(p.str(d, p.init[0]), "(at b1 shelf)");
}

struct BadInput {
  const char* name;
  const char* text;
  const char* place;     // where the error must point (first occurrence in text)
  const char* message;   // a part of the message
};

class DomainErrors : public ::testing::TestWithParam<BadInput> {};

TEST_P(DomainErrors, NameLineColumnAndWhatWasExpected) {
  const BadInput& b = GetParam();
  try {
    (void)parse_domain_text(b.text, "bad.pddl");
    FAIL() << "no error for " << b.name;
  } catch (const UnsupportedFeature& e) {
    FAIL() << "reported as unsupported: " << e.what();
  } catch (const SyntaxError& e) {
    auto [line, col] = where(b.text, b.place);
    EXPECT_EQ(e.where().file, "bad.pddl");
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_EQ(e.where().column, col) << e.what();
    EXPECT_NE(e.message().find(b.message), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.pddl:" + std::to_string(line) + ":" + std::to_string(col)), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Malformed, DomainErrors,
    ::testing::Values(
        BadInput{"unclosed", "(define (domain d)\n  (:predicates (p ?x))\n", "(define", "never closed"},
        BadInput{"not_define", "(domain d)", "(domain", "expected (define (domain NAME)"},
        BadInput{"unknown_predicate",
                 "(define (domain d)\n (:predicates (p ?x))\n (:action a :parameters (?x)\n   :precondition (q ?x)\n   :effect (p ?x)))",
                 "q ?x", "unknown predicate 'q'"},
        BadInput{"arity",
                 "(define (domain d)\n (:predicates (p ?x))\n (:action a :parameters (?x)\n   :effect (p ?x ?x)))",
                 "(p ?x ?x)", "takes 1 argument(s), found 2"},
        BadInput{"unknown_variable",
                 "(define (domain d)\n (:predicates (p ?x))\n (:action a :parameters (?x)\n   :effect (p ?y)))", "?y",
                 "unknown variable '?y'"},
        BadInput{"unknown_type", "(define (domain d)\n (:types block)\n (:predicates (on ?x - blok)))", "blok",
                 "unknown type 'blok'"},
        BadInput{"dash_without_type", "(define (domain d)\n (:types block -))", "-)", "expected a type after '-'"},
        BadInput{"wrong_type",
                 "(define (domain d)\n (:types a b)\n (:constants c1 - b)\n (:predicates (p ?x - a))\n"
                 " (:action x :effect (p c1)))",
                 "c1)", "must be of type 'a'"},
        BadInput{"bad_key",
                 "(define (domain d)\n (:predicates (p))\n (:action a :parameters () :pre (p) :effect (p)))", ":pre ",
                 "expected :parameters, :precondition or :effect"},
        BadInput{"duplicate_predicate", "(define (domain d)\n (:predicates (p) (P ?x)))", "P ?x",
                 "declared twice"},
        BadInput{"effect_equality",
                 "(define (domain d)\n (:predicates (p ?x))\n (:action a :parameters (?x ?y) :effect (= ?x ?y)))",
                 "(= ?x", "cannot make (= ...)"},
        BadInput{"type_cycle", "(define (domain d)\n (:types a - b b - a))", "b - a", "its own supertype"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

class UnsupportedFeatures : public ::testing::TestWithParam<BadInput> {};

TEST_P(UnsupportedFeatures, AreReportedAsSuchAtTheirPlace) {
  const BadInput& b = GetParam();
  try {
    (void)parse_domain_text(b.text, "unsup.pddl");
    FAIL() << "no error for " << b.name;
  } catch (const UnsupportedFeature& e) {
    auto [line, col] = where(b.text, b.place);
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_EQ(e.where().column, col) << e.what();
    EXPECT_NE(e.message().find("unsupported feature"), std::string::npos);
    EXPECT_NE(e.message().find(b.message), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Domains, UnsupportedFeatures,
    ::testing::Values(
        BadInput{"requirement", "(define (domain d)\n  (:requirements :strips :conditional-effects))",
                 ":conditional-effects", "requirement :conditional-effects"},
        BadInput{"when",
                 "(define (domain d)\n (:predicates (p) (q))\n (:action a :effect (and (p) (when (q) (p)))))",
                 "(when", "(when ...)"},
        BadInput{"forall_effect",
                 "(define (domain d)\n (:predicates (p ?x))\n (:action a :effect (forall (?x) (p ?x))))", "(forall",
                 "(forall ...)"},
        BadInput{"or", "(define (domain d)\n (:predicates (p) (q))\n (:action a :precondition (or (p) (q)) :effect (p)))",
                 "(or", "(or ...)"},
        BadInput{"functions", "(define (domain d)\n (:functions (total-cost)))", "(:functions", "(:functions ...)"},
        BadInput{"increase",
                 "(define (domain d)\n (:predicates (p))\n (:action a :effect (and (p) (increase (total-cost) 1))))",
                 "(increase", "numeric"},
        BadInput{"either", "(define (domain d)\n (:types a b)\n (:predicates (p ?x - (either a b))))", "(either",
                 "either"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(PddlParser, ProblemErrorsNameTheirPlace) {
  const Domain& d = test::blocks_domain();
  auto error = [&](const std::string& text) -> std::string {
    try {
      (void)parse_problem_text(text, d, "p.pddl");
    } catch (const SyntaxError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(error("(define (problem p) (:domain blocks)\n (:objects a - block)\n (:init (clear z))\n (:goal (clear a)))")
                .substr(0, 12),
            "p.pddl:3:16:");
  EXPECT_NE(error("(define (problem p) (:domain logistics) (:goal (and)))").find("p.pddl:1:30: problem is for domain 'logistics'"),
            std::string::npos);
  EXPECT_NE(error("(define (problem p) (:domain blocks) (:objects a))").find("expected a (:goal ...) section"),
            std::string::npos);
  EXPECT_NE(error("(define (problem p) (:domain blocks) (:objects a - block) (:init (on a)) (:goal (and)))")
                .find("p.pddl:1:66: predicate 'on' takes 2 argument(s), found 1"),
            std::string::npos);
  EXPECT_NE(error("(define (problem p) (:domain blocks) (:objects a - block) (:init (= (total-cost) 0)) (:goal (and)))")
                .find("p.pddl:1:66: unsupported feature"),
            std::string::npos);
  EXPECT_NE(error("(define (problem p) (:domain blocks) (:objects a - block) (:goal (clear a)) (:metric minimize (total-cost)))")
                .find("unsupported feature: (:metric"),
            std::string::npos);
  EXPECT_NE(error("(define (problem p) (:domain blocks) (:objects a a - block) (:goal (and)))").find("declared twice"),
            std::string::npos);
}

TEST(PddlParser, PlanText) {
  Plan p = parse_plan_text("; a plan\n(PICK-UP a)\n(stack a b) ; done\n");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0], (PlanStep{"pick-up", {"a"}}));
  EXPECT_EQ(p[1].str(), "(stack a b)");
  EXPECT_THROW(parse_plan_text("(stack ?x b)"), SyntaxError);
}

TEST(ProblemBuilder, BuildsInMemoryAndExplainsMistakes) {
  const Domain& d = test::blocks_domain();
  ProblemBuilder b(d, "Kb");
  b.object("Box1", "block").object("box2", "BLOCK");
  b.init("on", {"box2", "box1"}).init("clear", {"box2"}).init("ontable", {"box1"}).init("handempty", {});
  b.goal("holding", {"box1"});
  const Problem& p = b.problem();
  EXPECT_EQ(p.name, "kb");
  ASSERT_EQ(p.objects.size(), 2u);
  EXPECT_EQ(p.str(d, p.init[0]), "(on box2 box1)");
  EXPECT_EQ(p.goal.size(), 1u);
  EXPECT_THROW(b.object("box1", "block"), std::invalid_argument);
  EXPECT_THROW(b.object("box3", "crate"), std::invalid_argument);
  EXPECT_THROW(b.init("on", {"box1"}), std::invalid_argument);
  EXPECT_THROW(b.init("under", {"box1"}), std::invalid_argument);
  EXPECT_THROW(b.goal("clear", {"box9"}), std::invalid_argument);
}

}  // namespace
}  // namespace fovea::seq::pddl
