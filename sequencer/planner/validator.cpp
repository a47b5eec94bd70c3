// Plan validation by direct simulation over ground atoms (see validator.hpp).
#include <set>

#include "sequencer/planner/validator.hpp"

namespace fovea::seq::pddl {

namespace {

std::string literal_text(const Domain& d, const Problem& p, const Literal& l, const std::vector<int>& args) {
  auto object = [&](const Term& t) { return p.objects[t.kind == Term::Kind::parameter ? args[t.index] : t.index].name; };
  std::string s = l.equality ? "(=" : "(" + d.predicates[l.predicate].name;
  for (const Term& t : l.args) s += " " + object(t);
  s += ")";
  return l.negated ? "(not " + s + ")" : s;
}

}  // namespace

ValidationResult validate_plan(const Domain& d, const Problem& p, const Plan& plan) {
  ValidationResult r;
  std::set<GroundAtom> state(p.init.begin(), p.init.end());
  for (size_t i = 0; i < plan.size(); ++i) {
    const PlanStep& step = plan[i];
    const std::string where = "step " + std::to_string(i + 1) + " " + step.str() + ": ";
    auto fail = [&](ValidationResult::Failure f, const std::string& why) {
      r.failure = f;
      r.step = i;
      r.reason = where + why;
      return r;
    };
    int a = d.find_action(step.action);
    if (a < 0) return fail(ValidationResult::Failure::unknown_action, "unknown action '" + step.action + "'");
    const ActionSchema& schema = d.actions[a];
    if (step.args.size() != schema.parameters.size())
      return fail(ValidationResult::Failure::bad_arguments,
                  "'" + schema.name + "' takes " + std::to_string(schema.parameters.size()) + " argument(s)");
    std::vector<int> args;
    for (size_t k = 0; k < step.args.size(); ++k) {
      int o = p.find_object(step.args[k]);
      if (o < 0) return fail(ValidationResult::Failure::bad_arguments, "unknown object '" + step.args[k] + "'");
      if (!d.is_subtype(p.objects[o].type, schema.parameters[k].type))
        return fail(ValidationResult::Failure::bad_arguments,
                    "object '" + step.args[k] + "' is not of type '" + d.types[schema.parameters[k].type].name + "'");
      args.push_back(o);
    }
    auto bind = [&](const Literal& l) {
      GroundAtom g{l.predicate, {}};
      for (const Term& t : l.args) g.args.push_back(t.kind == Term::Kind::parameter ? args[t.index] : t.index);
      return g;
    };
    for (const Literal& l : schema.precondition) {
      GroundAtom g = bind(l);
      bool truth = l.equality ? g.args[0] == g.args[1] : state.count(g) > 0;
      if (truth == l.negated)
        return fail(ValidationResult::Failure::precondition,
                    "precondition " + literal_text(d, p, l, args) + " is false");
    }
    // Deletes first, then adds (PDDL semantics).
    for (const Literal& l : schema.effect)
      if (l.negated) state.erase(bind(l));
    for (const Literal& l : schema.effect)
      if (!l.negated) state.insert(bind(l));
  }
  for (const GroundLiteral& g : p.goal) {
    bool truth = g.equality ? g.atom.args[0] == g.atom.args[1] : state.count(g.atom) > 0;
    if (truth != g.negated) continue;
    std::string text = g.equality ? "(= " + p.objects[g.atom.args[0]].name + " " + p.objects[g.atom.args[1]].name + ")"
                                  : p.str(d, g.atom);
    r.failure = ValidationResult::Failure::goal;
    r.step = plan.size();
    r.reason = "after the plan, goal " + (g.negated ? "(not " + text + ")" : text) + " is false";
    return r;
  }
  return r;
}

}  // namespace fovea::seq::pddl
