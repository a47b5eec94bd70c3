// Look-ups on parsed domains and problems, and ProblemBuilder (a Problem made in memory).
#include <cctype>
#include <stdexcept>

#include "sequencer/planner/pddl.hpp"

namespace fovea::seq::pddl {

namespace {

template <class T>
int find_named(const std::vector<T>& v, const std::string& name) {
  for (size_t i = 0; i < v.size(); ++i)
    if (v[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string fold(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

int Domain::find_type(const std::string& n) const { return find_named(types, n); }
int Domain::find_predicate(const std::string& n) const { return find_named(predicates, n); }
int Domain::find_action(const std::string& n) const { return find_named(actions, n); }
int Domain::find_constant(const std::string& n) const { return find_named(constants, n); }

bool Domain::is_subtype(int type, int ancestor) const {
  for (int t = type; t >= 0; t = types[t].parent)
    if (t == ancestor) return true;
  return false;
}

std::vector<bool> Domain::static_predicates() const {
  std::vector<bool> is_static(predicates.size(), true);
  for (const ActionSchema& a : actions)
    for (const Literal& l : a.effect) is_static[l.predicate] = false;
  return is_static;
}

int Problem::find_object(const std::string& n) const { return find_named(objects, n); }

std::string Problem::str(const Domain& domain, const GroundAtom& atom) const {
  std::string s = "(" + domain.predicates[atom.predicate].name;
  for (int a : atom.args) s += " " + objects[a].name;
  return s + ")";
}

std::string PlanStep::str() const {
  std::string s = "(" + action;
  for (const std::string& a : args) s += " " + a;
  return s + ")";
}

ProblemBuilder::ProblemBuilder(const Domain& domain, std::string name) : domain_(domain) {
  problem_.name = fold(std::move(name));
  problem_.objects = domain.constants;
  for (size_t i = 0; i < problem_.objects.size(); ++i) object_index_[problem_.objects[i].name] = static_cast<int>(i);
}

ProblemBuilder& ProblemBuilder::object(const std::string& name, const std::string& type) {
  const std::string n = fold(name);
  if (n.empty() || n[0] == '?' || n.find_first_of("() ;\t\n\"") != std::string::npos)
    throw std::invalid_argument("object name '" + name + "' is not a PDDL name");
  int t = domain_.find_type(fold(type));
  if (t < 0) throw std::invalid_argument("object '" + name + "': unknown type '" + type + "' in domain " + domain_.name);
  if (!object_index_.emplace(n, static_cast<int>(problem_.objects.size())).second)
    throw std::invalid_argument("object '" + name + "' is declared twice (or is a constant of the domain)");
  problem_.objects.push_back({n, t});
  return *this;
}

GroundAtom ProblemBuilder::atom(const std::string& predicate, const std::vector<std::string>& args) const {
  int p = domain_.find_predicate(fold(predicate));
  if (p < 0) throw std::invalid_argument("unknown predicate '" + predicate + "' in domain " + domain_.name);
  const Predicate& pred = domain_.predicates[p];
  if (args.size() != pred.parameter_types.size())
    throw std::invalid_argument("predicate '" + pred.name + "' takes " + std::to_string(pred.parameter_types.size()) +
                                " argument(s), given " + std::to_string(args.size()));
  GroundAtom g{p, {}};
  for (size_t i = 0; i < args.size(); ++i) {
    auto it = object_index_.find(fold(args[i]));
    if (it == object_index_.end()) throw std::invalid_argument("unknown object '" + args[i] + "' in (" + pred.name + " ...)");
    const Object& o = problem_.objects[it->second];
    if (!domain_.is_subtype(o.type, pred.parameter_types[i]))
      throw std::invalid_argument("object '" + o.name + "' is of type '" + domain_.types[o.type].name + "', but '" +
                                  pred.name + "' expects '" + domain_.types[pred.parameter_types[i]].name + "'");
    g.args.push_back(it->second);
  }
  return g;
}

ProblemBuilder& ProblemBuilder::init(const std::string& predicate, const std::vector<std::string>& args) {
  GroundAtom g = atom(predicate, args);
  for (const GroundAtom& a : problem_.init)
    if (a == g) return *this;
  problem_.init.push_back(std::move(g));
  return *this;
}

ProblemBuilder& ProblemBuilder::goal(const std::string& predicate, const std::vector<std::string>& args, bool negated) {
  problem_.goal.push_back({negated, false, atom(predicate, args)});
  return *this;
}

}  // namespace fovea::seq::pddl
