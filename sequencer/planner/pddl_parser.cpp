// PDDL domain and problem parser over the S-expression reader (see pddl.hpp for the fragment).
#include <algorithm>
#include <cctype>
#include <functional>
#include <map>
#include <set>

#include "sequencer/planner/pddl.hpp"

namespace fovea::seq::pddl {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The folded name of a symbol, or "" for anything else.
std::string sym(const SExpr& e) { return e.is_symbol() ? lower(e.text) : std::string(); }
std::string head(const SExpr& e) { return lower(std::string(e.head())); }

[[noreturn]] void fail(const SExpr& at, const std::string& message) { throw SyntaxError(at.where, message); }
[[noreturn]] void unsupported(const SExpr& at, const std::string& what) {
  throw UnsupportedFeature(at.where, "unsupported feature: " + what +
                                         " (the planner handles :strips :typing :equality :negative-preconditions)");
}

// How a construct is described in an error: a symbol as written, a list by its head.
std::string describe(const SExpr& e) {
  if (e.is_list()) return e.items.empty() ? "()" : "(" + (e[0].is_symbol() ? e[0].text : std::string("...")) + " ...)";
  if (e.kind == SExpr::Kind::string) return "a string";
  return "'" + e.text + "'";
}

const std::set<std::string> kSupportedRequirements = {":strips", ":typing", ":equality", ":negative-preconditions"};

void check_requirements(const SExpr& section, std::vector<std::string>& out) {
  for (size_t i = 1; i < section.size(); ++i) {
    const std::string r = sym(section[i]);
    if (r.empty() || r[0] != ':') fail(section[i], "expected a requirement such as :strips, found " + describe(section[i]));
    if (!kSupportedRequirements.count(r)) unsupported(section[i], "requirement " + r);
    out.push_back(r);
  }
}

// `a b - t c` → {a: t, b: t, c: nullptr (object)}.
struct TypedName {
  const SExpr* name;
  const SExpr* type;  // nullptr: `object`
};

std::vector<TypedName> typed_list(const SExpr& list, size_t from, bool variables, const char* what) {
  std::vector<TypedName> out;
  size_t untyped = 0;  // first entry of out still waiting for its type
  for (size_t i = from; i < list.size(); ++i) {
    const SExpr& e = list[i];
    if (e.is_symbol("-")) {
      if (untyped == out.size()) fail(e, std::string("expected ") + what + " before '-'");
      if (i + 1 >= list.size()) fail(e, "expected a type after '-'");
      const SExpr& t = list[++i];
      if (head(t) == "either") unsupported(t, "(either ...) types");
      if (!t.is_symbol() || t.is_variable()) fail(t, "expected a type name after '-', found " + describe(t));
      for (; untyped < out.size(); ++untyped) out[untyped].type = &t;
      continue;
    }
    if (!e.is_symbol() || e.is_variable() != variables)
      fail(e, std::string("expected ") + what + ", found " + describe(e));
    out.push_back({&e, nullptr});
  }
  return out;
}

// The named, typed things an atom's arguments may refer to.
struct Resolved {
  Term term;
  int type = 0;
};
using Resolver = std::function<Resolved(const SExpr&)>;

class Parser {
 public:
  explicit Parser(Domain& d) : d_(d) {}

  int type_of(const SExpr* t) const {
    if (!t) return 0;
    int i = d_.find_type(sym(*t));
    if (i < 0) fail(*t, "unknown type '" + t->text + "' (declare it in :types)");
    return i;
  }

  void types(const SExpr& section) {
    std::set<int> declared;
    for (const TypedName& tn : typed_list(section, 1, false, "a type name")) {
      int parent = tn.type ? declare_type(*tn.type) : 0;
      int child = declare_type(*tn.name);
      if (child == 0) {
        if (parent != 0) fail(*tn.name, "'object' is the root type and has no supertype");
        continue;
      }
      if (!declared.insert(child).second) fail(*tn.name, "type '" + tn.name->text + "' is declared twice");
      for (int up = parent; up >= 0; up = d_.types[up].parent)
        if (up == child) fail(*tn.name, "type '" + tn.name->text + "' would be its own supertype");
      d_.types[child].parent = parent;
    }
  }

  void constants(const SExpr& section) {
    for (const TypedName& tn : typed_list(section, 1, false, "a constant name")) {
      std::string name = sym(*tn.name);
      if (d_.find_constant(name) >= 0) fail(*tn.name, "constant '" + tn.name->text + "' is declared twice");
      d_.constants.push_back({name, type_of(tn.type)});
    }
  }

  void predicates(const SExpr& section) {
    for (size_t i = 1; i < section.size(); ++i) {
      const SExpr& p = section[i];
      if (!p.is_list() || p.items.empty() || !p[0].is_symbol() || p[0].is_variable())
        fail(p, "expected a predicate declaration such as (on ?x - block ?y - block), found " + describe(p));
      Predicate pred{sym(p[0]), {}};
      if (pred.name == "=") fail(p[0], "'=' is built in (:equality) and cannot be declared");
      if (d_.find_predicate(pred.name) >= 0) fail(p[0], "predicate '" + p[0].text + "' is declared twice");
      for (const TypedName& tn : typed_list(p, 1, true, "a ?variable")) pred.parameter_types.push_back(type_of(tn.type));
      d_.predicates.push_back(std::move(pred));
    }
  }

  void action(const SExpr& section) {
    if (section.size() < 2 || !section[1].is_symbol() || section[1].is_variable())
      fail(section, "expected an action name after :action");
    ActionSchema a;
    a.name = sym(section[1]);
    a.where = section.where;
    if (d_.find_action(a.name) >= 0) fail(section[1], "action '" + section[1].text + "' is declared twice");
    std::map<std::string, const SExpr*> parts;
    for (size_t i = 2; i < section.size(); i += 2) {
      const std::string key = sym(section[i]);
      if (key != ":parameters" && key != ":precondition" && key != ":effect") {
        if (key == ":duration" || key == ":condition")
          unsupported(section[i], "durative actions (" + key + ")");
        fail(section[i], "expected :parameters, :precondition or :effect, found " + describe(section[i]));
      }
      if (i + 1 >= section.size()) fail(section[i], "expected a value after " + key);
      if (!parts.emplace(key, &section[i + 1]).second) fail(section[i], key + " is given twice");
    }
    if (auto p = parts.find(":parameters"); p != parts.end()) {
      if (!p->second->is_list()) fail(*p->second, "expected a parameter list such as (?x - block)");
      for (const TypedName& tn : typed_list(*p->second, 0, true, "a ?variable")) {
        std::string name = sym(*tn.name);
        for (const Object& q : a.parameters)
          if (q.name == name) fail(*tn.name, "parameter '" + tn.name->text + "' is declared twice");
        a.parameters.push_back({name, type_of(tn.type)});
      }
    }
    Resolver scope = [this, &a](const SExpr& t) -> Resolved {
      if (t.is_variable()) {
        const std::string name = sym(t);
        for (size_t i = 0; i < a.parameters.size(); ++i)
          if (a.parameters[i].name == name)
            return {{Term::Kind::parameter, static_cast<int>(i)}, a.parameters[i].type};
        fail(t, "unknown variable '" + t.text + "' (not a parameter of action '" + a.name + "')");
      }
      int c = t.is_symbol() ? d_.find_constant(sym(t)) : -1;
      if (c < 0) fail(t, "expected a ?parameter or a constant of the domain, found " + describe(t));
      return {{Term::Kind::constant, c}, d_.constants[c].type};
    };
    if (auto p = parts.find(":precondition"); p != parts.end()) condition(*p->second, false, scope, a.precondition);
    if (auto p = parts.find(":effect"); p != parts.end()) effect(*p->second, scope, a.effect);
    d_.actions.push_back(std::move(a));
  }

  // A goal description: conjunctions of (negated) atoms and equalities, flattened into `out`.
  void condition(const SExpr& e, bool negated, const Resolver& scope, std::vector<Literal>& out) const {
    if (!e.is_list()) fail(e, "expected a condition such as (clear ?x), (not ...) or (and ...), found " + describe(e));
    if (e.items.empty()) return;  // `()`: no condition
    const std::string h = head(e);
    if (h == "and") {
      if (negated) unsupported(e, "(not (and ...)), a disjunction (:disjunctive-preconditions)");
      for (size_t i = 1; i < e.size(); ++i) condition(e[i], false, scope, out);
      return;
    }
    if (h == "not") {
      if (e.size() != 2) fail(e, "expected exactly one condition in (not ...)");
      if (negated) fail(e, "expected an atom inside (not ...), found another (not ...)");
      condition(e[1], true, scope, out);
      return;
    }
    if (h == "or" || h == "imply") unsupported(e, "(" + h + " ...) (:disjunctive-preconditions)");
    if (h == "exists") unsupported(e, "(exists ...) (:existential-preconditions)");
    if (h == "forall") unsupported(e, "(forall ...) (:universal-preconditions)");
    if (h == "when") unsupported(e, "(when ...) in a condition");
    if (h == "<" || h == ">" || h == "<=" || h == ">=") unsupported(e, "numeric comparison (" + h + " ...) (:numeric-fluents)");
    out.push_back(literal(e, negated, scope));
  }

  void effect(const SExpr& e, const Resolver& scope, std::vector<Literal>& out) const {
    if (!e.is_list()) fail(e, "expected an effect such as (clear ?x), (not ...) or (and ...), found " + describe(e));
    if (e.items.empty()) return;
    const std::string h = head(e);
    if (h == "and") {
      for (size_t i = 1; i < e.size(); ++i) effect(e[i], scope, out);
      return;
    }
    if (h == "when") unsupported(e, "(when ...) (:conditional-effects)");
    if (h == "forall") unsupported(e, "(forall ...) in an effect (:conditional-effects)");
    if (h == "increase" || h == "decrease" || h == "assign" || h == "scale-up" || h == "scale-down")
      unsupported(e, "(" + h + " ...) (:numeric-fluents / :action-costs)");
    bool negated = false;
    const SExpr* atom = &e;
    if (h == "not") {
      if (e.size() != 2 || !e[1].is_list()) fail(e, "expected exactly one atom in (not ...)");
      negated = true;
      atom = &e[1];
    }
    if (head(*atom) == "=") fail(*atom, "an effect cannot make (= ...) true or false");
    if (head(*atom) == "not" || head(*atom) == "and") fail(*atom, "expected an atom inside (not ...)");
    out.push_back(literal(*atom, negated, scope));
  }

  Literal literal(const SExpr& e, bool negated, const Resolver& scope) const {
    Literal l;
    l.negated = negated;
    l.where = e.where;
    const std::string h = head(e);
    if (h.empty()) fail(e, "expected an atom such as (clear ?x), found " + describe(e));
    if (h == "=") {
      if (e.size() != 3) fail(e, "expected two terms in (= t1 t2)");
      l.equality = true;
      for (size_t i = 1; i < 3; ++i) l.args.push_back(scope(e[i]).term);
      return l;
    }
    l.predicate = d_.find_predicate(h);
    if (l.predicate < 0) fail(e[0], "unknown predicate '" + e[0].text + "' (declare it in :predicates)");
    const Predicate& p = d_.predicates[l.predicate];
    if (e.size() - 1 != p.parameter_types.size())
      fail(e, "predicate '" + p.name + "' takes " + std::to_string(p.parameter_types.size()) + " argument(s), found " +
                  std::to_string(e.size() - 1));
    for (size_t i = 1; i < e.size(); ++i) {
      Resolved r = scope(e[i]);
      int want = p.parameter_types[i - 1];
      if (!d_.is_subtype(r.type, want) && !d_.is_subtype(want, r.type))
        fail(e[i], "argument " + std::to_string(i) + " of '" + p.name + "' must be of type '" + d_.types[want].name +
                       "', found '" + e[i].text + "' of type '" + d_.types[r.type].name + "'");
      l.args.push_back(r.term);
    }
    return l;
  }

 private:
  int declare_type(const SExpr& name) {
    const std::string n = sym(name);
    int i = d_.find_type(n);
    if (i >= 0) return i;
    d_.types.push_back({n, 0});
    return static_cast<int>(d_.types.size()) - 1;
  }

  Domain& d_;
};

// `(define (KIND NAME) ...)` → NAME; sections follow from index 2.
std::string define_header(const SExpr& define, const char* kind) {
  const std::string k = kind;
  if (!define.is_list() || head(define) != "define")
    fail(define, "expected (define (" + k + " NAME) ...), found " + describe(define));
  if (define.size() < 2 || head(define[1]) != k || define[1].size() != 2 || !define[1][1].is_symbol())
    fail(define.size() < 2 ? define : define[1], "expected (" + k + " NAME) after define");
  return sym(define[1][1]);
}

const SExpr& section_at(const SExpr& define, size_t i) {
  const SExpr& s = define[i];
  if (!s.is_list() || s.items.empty() || !s[0].is_symbol() || s[0].text.empty() || s[0].text[0] != ':')
    fail(s, "expected a section such as (:predicates ...), found " + describe(s));
  return s;
}

}  // namespace

Domain parse_domain(const SExpr& define) {
  Domain d;
  d.name = define_header(define, "domain");
  d.types.push_back({"object", -1});
  Parser p(d);
  for (size_t i = 2; i < define.size(); ++i) {
    const SExpr& s = section_at(define, i);
    const std::string h = head(s);
    if (h == ":requirements") check_requirements(s, d.requirements);
    else if (h == ":types") p.types(s);
    else if (h == ":constants") p.constants(s);
    else if (h == ":predicates") p.predicates(s);
    else if (h == ":action") p.action(s);
    else if (h == ":functions") unsupported(s, "(:functions ...) (:numeric-fluents / :action-costs)");
    else if (h == ":derived") unsupported(s, "(:derived ...) (:derived-predicates)");
    else if (h == ":durative-action") unsupported(s, "(:durative-action ...) (:durative-actions)");
    else if (h == ":constraints") unsupported(s, "(:constraints ...)");
    else fail(s, "expected :requirements, :types, :constants, :predicates or :action, found " + s[0].text);
  }
  return d;
}

Problem parse_problem(const SExpr& define, const Domain& domain) {
  Problem pr;
  pr.name = define_header(define, "problem");
  pr.objects = domain.constants;
  Domain scratch = domain;  // the condition parser resolves constants in a domain: give it the objects
  Parser p(scratch);
  std::vector<std::string> requirements;
  bool have_goal = false;
  for (size_t i = 2; i < define.size(); ++i) {
    const SExpr& s = section_at(define, i);
    const std::string h = head(s);
    if (h == ":domain") {
      if (s.size() != 2 || !s[1].is_symbol()) fail(s, "expected (:domain NAME)");
      if (sym(s[1]) != domain.name)
        fail(s[1], "problem is for domain '" + s[1].text + "', but the domain is '" + domain.name + "'");
    } else if (h == ":requirements") {
      check_requirements(s, requirements);
    } else if (h == ":objects") {
      for (const TypedName& tn : typed_list(s, 1, false, "an object name")) {
        std::string name = sym(*tn.name);
        if (pr.find_object(name) >= 0) fail(*tn.name, "object '" + tn.name->text + "' is declared twice (or is a constant)");
        pr.objects.push_back({name, p.type_of(tn.type)});
      }
      scratch.constants = pr.objects;
    } else if (h == ":init") {
      Resolver ground = [&](const SExpr& t) -> Resolved {
        int o = t.is_symbol() && !t.is_variable() ? pr.find_object(sym(t)) : -1;
        if (o < 0) fail(t, "expected an object of the problem, found " + describe(t));
        return {{Term::Kind::constant, o}, pr.objects[o].type};
      };
      for (size_t k = 1; k < s.size(); ++k) {
        const SExpr& a = s[k];
        const std::string ah = head(a);
        if (ah == "=") unsupported(a, "(= ...) in :init, a numeric fluent (:numeric-fluents)");
        if (ah == "at" && scratch.find_predicate("at") < 0) unsupported(a, "timed initial literals");
        if (ah == "not" || ah == "and") fail(a, "expected a true atom such as (clear a) in :init (the rest is false)");
        Literal l = p.literal(a, false, ground);
        GroundAtom g{l.predicate, {}};
        for (const Term& t : l.args) g.args.push_back(t.index);
        const Predicate& pred = domain.predicates[g.predicate];
        for (size_t j = 0; j < g.args.size(); ++j)
          if (!domain.is_subtype(pr.objects[g.args[j]].type, pred.parameter_types[j]))
            fail(a[j + 1], "object '" + a[j + 1].text + "' is not of type '" +
                               domain.types[pred.parameter_types[j]].name + "' that '" + pred.name + "' expects");
        pr.init.push_back(std::move(g));
      }
    } else if (h == ":goal") {
      if (s.size() != 2) fail(s, "expected one condition in (:goal ...)");
      Resolver ground = [&](const SExpr& t) -> Resolved {
        if (t.is_variable()) unsupported(t, "variables in the goal (quantified goals)");
        int o = t.is_symbol() ? pr.find_object(sym(t)) : -1;
        if (o < 0) fail(t, "expected an object of the problem, found " + describe(t));
        return {{Term::Kind::constant, o}, pr.objects[o].type};
      };
      std::vector<Literal> goal;
      p.condition(s[1], false, ground, goal);
      for (const Literal& l : goal) {
        GroundLiteral g{l.negated, l.equality, {l.predicate, {}}};
        for (const Term& t : l.args) g.atom.args.push_back(t.index);
        pr.goal.push_back(std::move(g));
      }
      have_goal = true;
    } else if (h == ":metric") {
      unsupported(s, "(:metric ...) (:numeric-fluents / :action-costs)");
    } else if (h == ":constraints") {
      unsupported(s, "(:constraints ...)");
    } else {
      fail(s, "expected :domain, :objects, :init or :goal, found " + s[0].text);
    }
  }
  if (!have_goal) fail(define, "expected a (:goal ...) section in the problem");
  std::sort(pr.init.begin(), pr.init.end());
  pr.init.erase(std::unique(pr.init.begin(), pr.init.end()), pr.init.end());
  return pr;
}

namespace {
const SExpr& single_define(const std::vector<SExpr>& all, const std::string& file, const char* what) {
  if (all.empty()) throw SyntaxError(Location{file, 1, 1}, std::string("expected (define (") + what + " NAME) ...), found nothing");
  if (all.size() > 1) fail(all[1], std::string("expected one (define (") + what + " ...)), found more after it");
  return all[0];
}
}  // namespace

Domain parse_domain_text(std::string_view text, const std::string& file) {
  return parse_domain(single_define(read_all(text, file), file, "domain"));
}

Problem parse_problem_text(std::string_view text, const Domain& domain, const std::string& file) {
  return parse_problem(single_define(read_all(text, file), file, "problem"), domain);
}

Domain read_domain_file(const std::string& path) { return parse_domain(single_define(read_file(path), path, "domain")); }

Problem read_problem_file(const std::string& path, const Domain& domain) {
  return parse_problem(single_define(read_file(path), path, "problem"), domain);
}

Plan parse_plan_text(std::string_view text, const std::string& file) {
  Plan plan;
  for (const SExpr& e : read_all(text, file)) {
    if (!e.is_list() || e.items.empty()) fail(e, "expected a plan step such as (stack a b), found " + describe(e));
    PlanStep step;
    for (const SExpr& a : e.items) {
      if (!a.is_symbol() || a.is_variable()) fail(a, "expected an action or object name, found " + describe(a));
      (step.action.empty() ? step.action : step.args.emplace_back()) = lower(a.text);
    }
    plan.push_back(std::move(step));
  }
  return plan;
}

}  // namespace fovea::seq::pddl
