// Grounding: schema instantiation with static pruning, then relaxed reachability (see task.hpp).
#include <algorithm>
#include <map>
#include <set>

#include "sequencer/planner/task.hpp"

namespace fovea::seq::planner {

using pddl::ActionSchema;
using pddl::Domain;
using pddl::GroundAtom;
using pddl::Literal;
using pddl::Problem;
using pddl::Term;

std::vector<uint64_t> Task::initial_state() const {
  std::vector<uint64_t> s(words, 0);
  for (int f : init) s[f >> 6] |= uint64_t{1} << (f & 63);
  return s;
}

bool Task::applicable(const uint64_t* s, int a) const {
  const GroundAction& ga = actions[a];
  for (int f : ga.pre)
    if (!holds(s, f)) return false;
  for (int f : ga.pre_false)
    if (holds(s, f)) return false;
  return true;
}

void Task::apply(const uint64_t* s, int a, uint64_t* out) const {
  if (out != s) std::copy(s, s + words, out);
  const GroundAction& ga = actions[a];
  for (int f : ga.del) out[f >> 6] &= ~(uint64_t{1} << (f & 63));
  for (int f : ga.add) out[f >> 6] |= uint64_t{1} << (f & 63);
}

bool Task::is_goal(const uint64_t* s) const {
  if (!impossible.empty()) return false;
  for (int f : goal)
    if (!holds(s, f)) return false;
  for (int f : goal_false)
    if (holds(s, f)) return false;
  return true;
}

std::vector<std::string> Task::true_facts(const uint64_t* s) const {
  std::vector<std::string> out;
  for (int f = 0; f < static_cast<int>(facts.size()); ++f)
    if (holds(s, f)) out.push_back(facts[f]);
  return out;
}

namespace {

// An instantiation of a schema before reachability: conditions as candidate fact ids.
struct Candidate {
  int schema;
  std::vector<int> args;
  std::vector<int> pre, pre_false, add, del;
};

class Grounder {
 public:
  Grounder(const Domain& d, const Problem& p, GroundingOptions o)
      : d_(d), p_(p), options_(o), static_(d.static_predicates()), init_(p.init.begin(), p.init.end()) {}

  Task run() {
    for (size_t s = 0; s < d_.actions.size(); ++s) instantiate(static_cast<int>(s));
    Task task;
    reach(task);
    goal(task);
    return task;
  }

 private:
  GroundAtom bind(const Literal& l, const std::vector<int>& args) const {
    GroundAtom g{l.predicate, {}};
    for (const Term& t : l.args) g.args.push_back(t.kind == Term::Kind::parameter ? args[t.index] : t.index);
    return g;
  }

  // Decided while instantiating: equalities and static predicates.
  bool decided(const Literal& l) const { return l.equality || static_[l.predicate]; }

  bool holds_statically(const Literal& l, const std::vector<int>& args) const {
    if (l.equality) {
      auto value = [&](const Term& t) { return t.kind == Term::Kind::parameter ? args[t.index] : t.index; };
      return (value(l.args[0]) == value(l.args[1])) != l.negated;
    }
    return (init_.count(bind(l, args)) > 0) != l.negated;
  }

  void instantiate(int s) {
    const ActionSchema& a = d_.actions[s];
    const size_t n = a.parameters.size();
    // Each decided literal is checked as soon as its last parameter is bound.
    std::vector<std::vector<const Literal*>> checks(n + 1);
    for (const Literal& l : a.precondition) {
      if (!decided(l)) continue;
      size_t last = 0;
      for (const Term& t : l.args)
        if (t.kind == Term::Kind::parameter) last = std::max(last, static_cast<size_t>(t.index) + 1);
      checks[last].push_back(&l);
    }
    std::vector<std::vector<int>> domain(n);
    for (size_t i = 0; i < n; ++i)
      for (size_t o = 0; o < p_.objects.size(); ++o)
        if (d_.is_subtype(p_.objects[o].type, a.parameters[i].type)) domain[i].push_back(static_cast<int>(o));
    std::vector<int> args(n, 0);
    for (const Literal* l : checks[0])
      if (!holds_statically(*l, args)) return;
    // Iterative depth-first enumeration; pos[i] is the next object to try for parameter i.
    std::vector<size_t> pos(n, 0);
    size_t depth = 0;
    if (n == 0) {
      emit(s, args);
      return;
    }
    for (;;) {
      if (pos[depth] == domain[depth].size()) {
        pos[depth] = 0;
        if (depth == 0) return;
        --depth;
        continue;
      }
      args[depth] = domain[depth][pos[depth]++];
      if (++tried_ > options_.max_candidates)
        throw GroundingLimit("grounding tries more than " + std::to_string(options_.max_candidates) +
                             " action instantiations (action '" + a.name + "'): the problem is too large");
      bool ok = true;
      for (const Literal* l : checks[depth + 1])
        if (!holds_statically(*l, args)) {
          ok = false;
          break;
        }
      if (!ok) continue;
      if (depth + 1 == n) emit(s, args);
      else ++depth;
    }
  }

  int intern(const GroundAtom& g) {
    auto [it, fresh] = atom_ids_.emplace(g, static_cast<int>(atoms_.size()));
    if (fresh) atoms_.push_back(g);
    return it->second;
  }

  void emit(int s, const std::vector<int>& args) {
    const ActionSchema& a = d_.actions[s];
    Candidate c{s, args, {}, {}, {}, {}};
    for (const Literal& l : a.precondition)
      if (!decided(l)) (l.negated ? c.pre_false : c.pre).push_back(intern(bind(l, args)));
    for (const Literal& l : a.effect) (l.negated ? c.del : c.add).push_back(intern(bind(l, args)));
    for (auto* v : {&c.pre, &c.pre_false, &c.add, &c.del}) {
      std::sort(v->begin(), v->end());
      v->erase(std::unique(v->begin(), v->end()), v->end());
    }
    // A fact both required true and false: never applicable.
    for (int f : c.pre)
      if (std::binary_search(c.pre_false.begin(), c.pre_false.end(), f)) return;
    candidates_.push_back(std::move(c));
  }

  // Relaxed reachability from the initial state, then renumbering of reached facts.
  void reach(Task& task) {
    std::vector<char> reached(atoms_.size(), 0);
    std::vector<int> queue;
    for (const GroundAtom& g : p_.init) {
      if (static_[g.predicate]) continue;
      int id = intern(g);
      if (id >= static_cast<int>(reached.size())) reached.resize(atoms_.size(), 0);
      if (!reached[id]) {
        reached[id] = 1;
        queue.push_back(id);
      }
    }
    reached.resize(atoms_.size(), 0);
    std::vector<std::vector<int>> wanted_by(atoms_.size());
    std::vector<size_t> missing(candidates_.size());
    std::vector<char> usable(candidates_.size(), 0);
    auto fire = [&](size_t c) {
      usable[c] = 1;
      for (int f : candidates_[c].add)
        if (!reached[f]) {
          reached[f] = 1;
          queue.push_back(f);
        }
    };
    for (size_t c = 0; c < candidates_.size(); ++c) {
      missing[c] = candidates_[c].pre.size();
      for (int f : candidates_[c].pre) wanted_by[f].push_back(static_cast<int>(c));
    }
    for (size_t c = 0; c < candidates_.size(); ++c)
      if (missing[c] == 0) fire(c);
    for (size_t q = 0; q < queue.size(); ++q)
      for (int c : wanted_by[queue[q]])
        if (--missing[c] == 0) fire(c);

    fact_id_.assign(atoms_.size(), -1);
    std::vector<int> order;
    for (size_t i = 0; i < atoms_.size(); ++i)
      if (reached[i]) order.push_back(static_cast<int>(i));
    std::sort(order.begin(), order.end(), [&](int x, int y) { return atoms_[x] < atoms_[y]; });  // stable names
    for (int i : order) {
      fact_id_[i] = static_cast<int>(task.facts.size());
      task.facts.push_back(p_.str(d_, atoms_[i]));
    }
    task.words = std::max<int>(1, static_cast<int>((task.facts.size() + 63) / 64));
    auto keep = [&](const std::vector<int>& v) {
      std::vector<int> out;
      for (int f : v)
        if (fact_id_[f] >= 0) out.push_back(fact_id_[f]);
      std::sort(out.begin(), out.end());
      return out;
    };
    for (size_t c = 0; c < candidates_.size(); ++c) {
      if (!usable[c]) continue;
      const Candidate& k = candidates_[c];
      GroundAction a;
      a.step.action = d_.actions[k.schema].name;
      for (int o : k.args) a.step.args.push_back(p_.objects[o].name);
      a.pre = keep(k.pre);
      a.pre_false = keep(k.pre_false);
      a.add = keep(k.add);
      for (int f : keep(k.del))
        if (!std::binary_search(a.add.begin(), a.add.end(), f)) a.del.push_back(f);
      task.actions.push_back(std::move(a));
    }
    for (const GroundAtom& g : p_.init)
      if (!static_[g.predicate]) task.init.push_back(fact_id_[atom_ids_.at(g)]);
    std::sort(task.init.begin(), task.init.end());
  }

  void goal(Task& task) {
    for (const pddl::GroundLiteral& l : p_.goal) {
      if (l.equality) {
        if ((l.atom.args[0] == l.atom.args[1]) == l.negated)
          task.impossible = "goal " + std::string(l.negated ? "(not (= " : "(= ") + p_.objects[l.atom.args[0]].name + " " +
                            p_.objects[l.atom.args[1]].name + (l.negated ? "))" : ")") + " is false";
        continue;
      }
      const std::string name = p_.str(d_, l.atom);
      if (static_[l.atom.predicate]) {
        if ((init_.count(l.atom) > 0) == l.negated)
          task.impossible = "goal " + (l.negated ? "(not " + name + ")" : name) + " is about a static predicate and false";
        continue;
      }
      auto it = atom_ids_.find(l.atom);
      int id = it == atom_ids_.end() ? -1 : fact_id_[it->second];
      if (id < 0) {
        if (!l.negated) task.impossible = "goal " + name + " can never become true (unreachable even ignoring deletes)";
        continue;
      }
      (l.negated ? task.goal_false : task.goal).push_back(id);
    }
    for (auto* v : {&task.goal, &task.goal_false}) {
      std::sort(v->begin(), v->end());
      v->erase(std::unique(v->begin(), v->end()), v->end());
    }
  }

  const Domain& d_;
  const Problem& p_;
  GroundingOptions options_;
  std::vector<bool> static_;
  std::set<GroundAtom> init_;
  size_t tried_ = 0;
  std::map<GroundAtom, int> atom_ids_;
  std::vector<GroundAtom> atoms_;
  std::vector<Candidate> candidates_;
  std::vector<int> fact_id_;
};

}  // namespace

Task ground(const Domain& domain, const Problem& problem, GroundingOptions options) {
  return Grounder(domain, problem, options).run();
}

}  // namespace fovea::seq::planner
