#pragma once
// PDDL domains and problems for the STRIPS planner (DESIGN §10): the fragment
// `:strips :typing :equality :negative-preconditions`.
//
//   Domain:  (define (domain NAME) (:requirements ...) (:types ...) (:constants ...)
//                    (:predicates ...) (:action NAME :parameters (...) :precondition GD :effect E)*)
//   Problem: (define (problem NAME) (:domain NAME) (:objects ...) (:init ATOM*) (:goal GD))
//
// GD is a conjunction (`and`, nested or not) of atoms, `(not ATOM)`, `(= t1 t2)` and
// `(not (= t1 t2))`; an effect is a conjunction of atoms and `(not ATOM)`. Types form a tree
// under `object`. PDDL is case-insensitive: every name is folded to lower case, and plans are
// written in the folded names. Anything outside the fragment (`:conditional-effects`, `forall`,
// `when`, `or`, numeric fluents, durative actions, ...) is an UnsupportedFeature error at its
// place, so a caller can tell "the planner cannot do this" from "the file is wrong".
//
// The parser sits on the S-expression reader (sequencer/sexpr.hpp); every error is a
// SyntaxError naming file:line:col and what was expected. Requirements are not enforced
// strictly: a domain that uses typing without declaring `:typing` is accepted.
//
// ProblemBuilder makes a Problem in memory (objects, init atoms, goal literals) against a parsed
// domain: the task-net interpreter exports its knowledge base that way, without writing PDDL text.

#include <map>
#include <string>
#include <vector>

#include "sequencer/sexpr.hpp"

namespace fovea::seq::pddl {

// A construct the parser understands but the planner does not implement.
class UnsupportedFeature : public SyntaxError {
 public:
  using SyntaxError::SyntaxError;
};

struct Type {
  std::string name;
  int parent = -1;  // index into Domain::types; -1 only for `object`, the root (index 0)
};

struct Object {
  std::string name;
  int type = 0;
};

struct Predicate {
  std::string name;
  std::vector<int> parameter_types;
};

// An argument of an atom in an action schema: a parameter of the action or a domain constant.
struct Term {
  enum class Kind { parameter, constant } kind = Kind::parameter;
  int index = 0;  // into ActionSchema::parameters or Domain::constants
};

// `(pred t...)`, `(not (pred t...))`, `(= t1 t2)` or `(not (= t1 t2))`.
struct Literal {
  bool negated = false;
  bool equality = false;  // then predicate is -1 and args has two terms
  int predicate = -1;
  std::vector<Term> args;
  Location where;
};

struct ActionSchema {
  std::string name;
  std::vector<Object> parameters;  // name (with '?') and type
  std::vector<Literal> precondition;
  std::vector<Literal> effect;     // never `equality`
  Location where;
};

struct Domain {
  std::string name;
  std::vector<std::string> requirements;  // as written, folded, e.g. ":typing"
  std::vector<Type> types;                // types[0] is `object`
  std::vector<Object> constants;
  std::vector<Predicate> predicates;
  std::vector<ActionSchema> actions;

  int find_type(const std::string& name) const;       // -1 when unknown
  int find_predicate(const std::string& name) const;  // -1 when unknown
  int find_action(const std::string& name) const;     // -1 when unknown
  int find_constant(const std::string& name) const;   // -1 when unknown
  // Whether `type` is `ancestor` or below it.
  bool is_subtype(int type, int ancestor) const;
  // Predicates no action adds or deletes: true or false for a whole problem (grounding prunes them).
  std::vector<bool> static_predicates() const;
};

// A ground atom over a problem's objects: Problem::objects indices, which list the domain's
// constants first.
struct GroundAtom {
  int predicate = 0;
  std::vector<int> args;
  auto operator<=>(const GroundAtom&) const = default;
};

struct GroundLiteral {
  bool negated = false;
  bool equality = false;  // then predicate is -1 and args has two objects
  GroundAtom atom;
};

struct Problem {
  std::string name;
  std::vector<Object> objects;  // the domain's constants first, then the problem's own objects
  std::vector<GroundAtom> init;
  std::vector<GroundLiteral> goal;

  int find_object(const std::string& name) const;  // -1 when unknown
  // "(on a b)" in PDDL names.
  std::string str(const Domain& domain, const GroundAtom& atom) const;
};

// One step of a plan in PDDL names: `(stack a b)` is {"stack", {"a", "b"}}.
struct PlanStep {
  std::string action;
  std::vector<std::string> args;
  std::string str() const;
  bool operator==(const PlanStep&) const = default;
};
using Plan = std::vector<PlanStep>;

// Parsers. Throw SyntaxError (or UnsupportedFeature, a SyntaxError) at the offending place.
Domain parse_domain(const SExpr& define);
Problem parse_problem(const SExpr& define, const Domain& domain);
Domain parse_domain_text(std::string_view text, const std::string& file = "");
Problem parse_problem_text(std::string_view text, const Domain& domain, const std::string& file = "");
Domain read_domain_file(const std::string& path);
Problem read_problem_file(const std::string& path, const Domain& domain);
// A plan in the `fovea plan` output format: one `(action arg ...)` per line, `;` comments.
Plan parse_plan_text(std::string_view text, const std::string& file = "");

// Builds a Problem in memory. Names are folded to lower case like parsed ones; a mistake
// (unknown type, predicate or object, wrong arity, argument of the wrong type, duplicate
// object) throws std::invalid_argument naming it.
class ProblemBuilder {
 public:
  explicit ProblemBuilder(const Domain& domain, std::string name = "exported");
  ProblemBuilder& object(const std::string& name, const std::string& type = "object");
  ProblemBuilder& init(const std::string& predicate, const std::vector<std::string>& args);
  ProblemBuilder& goal(const std::string& predicate, const std::vector<std::string>& args, bool negated = false);
  const Problem& problem() const { return problem_; }

 private:
  GroundAtom atom(const std::string& predicate, const std::vector<std::string>& args) const;
  const Domain& domain_;
  Problem problem_;
  std::map<std::string, int> object_index_;
};

}  // namespace fovea::seq::pddl
