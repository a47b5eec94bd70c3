// The task-net loader: S-expressions → RapDef, with every check that can be made before running.

#include <algorithm>
#include <map>
#include <set>

#include "sequencer/tasknet.hpp"
#include "sequencer/term.hpp"

namespace fovea::seq {

namespace {

const std::set<std::string, std::less<>> kReserved = {"sequence", "try-in-order", "parallel", "parallel-or",
                                                      "wait-for", "plan",         "tell",     "retract",
                                                      "fail",     "cleanup",      "define-rap", "method",
                                                      "context",  "task-net",     "succeed",  "not"};

[[noreturn]] void fail_at(const SExpr& e, const std::string& message) { throw SyntaxError(e.where, message); }

std::string plural(size_t n, const char* word) { return std::to_string(n) + " " + word + (n == 1 ? "" : "s"); }

void collect_variables(const SExpr& e, std::set<std::string>& out) {
  if (e.is_variable()) out.insert(e.text);
  for (const SExpr& i : e.items) collect_variables(i, out);
}

class Parser {
 public:
  Parser(const SkillCatalog& skills, std::map<std::string, size_t> rap_arity)
      : skills_(skills), rap_arity_(std::move(rap_arity)) {}

  TaskNode node(const SExpr& e, const std::string& label = "") {
    if (!e.is_list() || e.items.empty() || !e[0].is_symbol())
      fail_at(e, "expected a task-net node such as (sequence ...) or (skill-name arg ...), found " + e.str());
    const std::string head(e.head());
    TaskNode n;
    n.label = label;
    n.where = e.where;
    static const std::map<std::string, TaskNode::Kind, std::less<>> constructs = {
        {"sequence", TaskNode::Kind::sequence}, {"try-in-order", TaskNode::Kind::try_in_order},
        {"parallel", TaskNode::Kind::parallel}, {"parallel-or", TaskNode::Kind::parallel_or}};
    if (auto c = constructs.find(head); c != constructs.end()) {
      n.kind = c->second;
      size_t end = e.size();
      if (end > 1 && e[end - 1].head() == "cleanup") {
        n.cleanup.push_back(cleanup(e[end - 1]));
        --end;
      }
      if (end < 2) fail_at(e, "(" + head + " ...) needs at least one step");
      for (size_t i = 1; i < end; ++i) n.children.push_back(node(e[i]));
      return n;
    }
    if (head == "wait-for") return wait_for(e, std::move(n));
    if (head == "plan") {
      n.kind = TaskNode::Kind::plan;
      if (e.size() < 2 || !e[1].is_list() || e[1].items.empty()) fail_at(e, "expected (plan GOAL [:time-limit S]) with GOAL a list such as (holding box-c)");
      n.pattern = e[1];
      n.timeout = keyword_seconds(e, 2, ":time-limit");
      return n;
    }
    if (head == "tell" || head == "retract") {
      n.kind = head == "tell" ? TaskNode::Kind::tell : TaskNode::Kind::retract;
      if (e.size() != 2 || !e[1].is_list() || e[1].items.empty()) fail_at(e, "expected (" + head + " (predicate arg ...))");
      n.pattern = e[1];
      return n;
    }
    if (head == "fail") {
      n.kind = TaskNode::Kind::fail;
      if (e.size() > 2 || (e.size() == 2 && e[1].kind != SExpr::Kind::string)) fail_at(e, "expected (fail [\"reason\"])");
      n.reason = e.size() == 2 ? e[1].text : "fail step";
      return n;
    }
    if (kReserved.count(head)) fail_at(e, "(" + head + " ...) is not allowed here");
    const SkillDecl* skill = skills_.find(head);
    auto rap = rap_arity_.find(head);
    if (skill || rap != rap_arity_.end()) return call(e, std::move(n), skill, rap == rap_arity_.end() ? 0 : rap->second);
    // (t1 NODE): a label, as in figure 19.
    if (e.size() == 2 && e[1].is_list() && label.empty()) return node(e[1], head);
    fail_at(e[0], "unknown skill or RAP '" + head + "': no define-rap of that name and no skills/*/" + head + ".json");
  }

  TaskNode cleanup(const SExpr& e) {
    if (e.size() < 2) fail_at(e, "(cleanup ...) needs at least one step");
    TaskNode seq;
    seq.kind = TaskNode::Kind::sequence;
    seq.label = "cleanup";
    seq.where = e.where;
    for (size_t i = 1; i < e.size(); ++i) seq.children.push_back(node(e[i]));
    return seq;
  }

 private:
  std::optional<double> keyword_seconds(const SExpr& e, size_t at, const char* keyword) {
    if (e.size() == at) return std::nullopt;
    if (e.size() != at + 2 || !e[at].is_symbol(keyword) || !e[at + 1].is_number() || e[at + 1].real < 0)
      fail_at(e.size() > at ? e[at] : e, std::string("expected ") + keyword + " SECONDS (a number >= 0) at the end of (" +
                                             std::string(e.head()) + " ...)");
    return e[at + 1].real;
  }

  TaskNode wait_for(const SExpr& e, TaskNode n) {
    n.kind = TaskNode::Kind::wait_for;
    if (e.size() < 2 || !e[1].is_list() || e[1].items.empty() || !e[1][0].is_symbol())
      fail_at(e, "expected (wait-for (event-name arg ...) [:timeout S])");
    n.pattern = e[1];
    const std::string event(e[1].head());
    const std::vector<const SkillDecl*> by = skills_.declaring(event);
    if (by.empty()) fail_at(e[1][0], "wait-for: no declared skill emits event '" + event + "'");
    const SkillEvent* ev = by.front()->event(event);
    if (e[1].size() - 1 > ev->payload.size())
      fail_at(e[1], "wait-for: event '" + event + "' has " + plural(ev->payload.size(), "payload field") +
                        ", the pattern gives " + plural(e[1].size() - 1, "argument"));
    n.timeout = keyword_seconds(e, 2, ":timeout");
    return n;
  }

  TaskNode call(const SExpr& e, TaskNode n, const SkillDecl* skill, size_t rap_arity) {
    n.kind = TaskNode::Kind::call;
    n.callee = e.head();
    n.calls_rap = skill == nullptr;
    size_t end = e.size();
    for (size_t i = 1; i < e.size(); ++i)
      if (e[i].is_symbol("=>")) {
        if (i + 2 != e.size() || !e[i + 1].is_variable()) fail_at(e[i], "expected => ?variable at the end of the call");
        if (!skill || !skill->result) fail_at(e[i], "'" + n.callee + "' returns no result to bind with =>");
        n.result_var = e[i + 1].text;
        end = i;
        break;
      }
    for (size_t i = 1; i < end; ++i) n.args.push_back(e[i]);
    const size_t want = skill ? skill->arguments.size() : rap_arity;
    if (n.args.size() != want)
      fail_at(e, std::string(skill ? "skill" : "RAP") + " '" + n.callee + "' takes " + plural(want, "argument") +
                     ", given " + std::to_string(n.args.size()));
    return n;
  }

  const SkillCatalog& skills_;
  std::map<std::string, size_t> rap_arity_;
};

// Every ?variable a call uses must be bound somewhere in the method: a parameter, the context,
// a `=> ?var`, or a wait-for pattern. Order is checked when the step runs.
void binding_sites(const TaskNode& n, std::set<std::string>& bound) {
  if (!n.result_var.empty()) bound.insert(n.result_var);
  if (n.kind == TaskNode::Kind::wait_for) collect_variables(n.pattern, bound);
  for (const TaskNode& c : n.children) binding_sites(c, bound);
  for (const TaskNode& c : n.cleanup) binding_sites(c, bound);
}

void check_bound(const TaskNode& n, const std::set<std::string>& bound) {
  if (n.kind == TaskNode::Kind::call || n.kind == TaskNode::Kind::tell || n.kind == TaskNode::Kind::plan) {
    std::set<std::string> used;
    for (const SExpr& a : n.args) collect_variables(a, used);
    if (n.kind != TaskNode::Kind::call) collect_variables(n.pattern, used);
    for (const std::string& v : used)
      if (v != "?_" && !bound.count(v))
        throw SyntaxError(n.where, "variable " + v + " is never bound in this method (not a parameter, in the context, or bound by => or wait-for)");
  }
  for (const TaskNode& c : n.children) check_bound(c, bound);
  for (const TaskNode& c : n.cleanup) check_bound(c, bound);
}

Method method(const SExpr& e, size_t index, Parser& p, const std::vector<std::string>& params) {
  Method m;
  m.where = e.where;
  m.name = "method-" + std::to_string(index + 1);
  size_t i = 1;
  if (e.size() > 1 && e[1].is_symbol()) m.name = e[i++].text;
  bool has_net = false;
  for (; i < e.size(); ++i) {
    const SExpr& c = e[i];
    if (c.head() == "context") {
      if (!m.context.empty()) fail_at(c, "a method has one (context ...)");
      for (size_t k = 1; k < c.size(); ++k) {
        if (!c[k].is_list() || c[k].items.empty()) fail_at(c[k], "a context pattern is a list such as (object ?type ?id)");
        m.context.push_back(c[k]);
      }
    } else if (c.head() == "task-net") {
      if (has_net) fail_at(c, "a method has one (task-net ...)");
      if (c.size() != 2) fail_at(c, "expected (task-net NODE) with exactly one node");
      m.net = p.node(c[1]);
      has_net = true;
    } else if (c.head() == "cleanup") {
      m.cleanup.push_back(p.cleanup(c));
    } else {
      fail_at(c, "expected (context ...), (task-net ...) or (cleanup ...) in a method, found " + c.str());
    }
  }
  if (!has_net) fail_at(e, "method '" + m.name + "' has no (task-net ...)");
  std::set<std::string> bound(params.begin(), params.end());
  for (const SExpr& c : m.context) collect_variables(c, bound);
  binding_sites(m.net, bound);
  for (const TaskNode& c : m.cleanup) binding_sites(c, bound);
  check_bound(m.net, bound);
  for (const TaskNode& c : m.cleanup) check_bound(c, bound);
  return m;
}

// The head (define-rap (name ?p ...) ...) without the body.
std::pair<std::string, std::vector<std::string>> signature(const SExpr& form) {
  if (form.head() != "define-rap") fail_at(form, "expected (define-rap (name ?param ...) ...) at top level, found " + form.str().substr(0, 60));
  if (form.size() < 2 || !form[1].is_list() || form[1].items.empty() || !form[1][0].is_symbol())
    fail_at(form, "expected (define-rap (name ?param ...) clause ...)");
  const SExpr& sig = form[1];
  const std::string name = sig[0].text;
  if (kReserved.count(name)) fail_at(sig[0], "'" + name + "' is a reserved word, not a RAP name");
  std::vector<std::string> params;
  for (size_t i = 1; i < sig.size(); ++i) {
    if (!sig[i].is_variable()) fail_at(sig[i], "RAP parameters are ?variables, found " + sig[i].str());
    if (std::find(params.begin(), params.end(), sig[i].text) != params.end())
      fail_at(sig[i], "parameter " + sig[i].text + " appears twice");
    params.push_back(sig[i].text);
  }
  return {name, params};
}

std::map<std::string, size_t> arities(const std::vector<RapDef>& raps) {
  std::map<std::string, size_t> out;
  for (const RapDef& r : raps) out[r.name] = r.params.size();
  return out;
}

}  // namespace

const char* kind_name(TaskNode::Kind k) {
  switch (k) {
    case TaskNode::Kind::sequence: return "sequence";
    case TaskNode::Kind::try_in_order: return "try-in-order";
    case TaskNode::Kind::parallel: return "parallel";
    case TaskNode::Kind::parallel_or: return "parallel-or";
    case TaskNode::Kind::call: return "call";
    case TaskNode::Kind::wait_for: return "wait-for";
    case TaskNode::Kind::plan: return "plan";
    case TaskNode::Kind::tell: return "tell";
    case TaskNode::Kind::retract: return "retract";
    case TaskNode::Kind::fail: return "fail";
  }
  return "?";
}

std::string TaskNode::describe() const {
  switch (kind) {
    case Kind::call: {
      std::string out = "(" + callee;
      for (const SExpr& a : args) out += " " + a.str();
      if (!result_var.empty()) out += " => " + result_var;
      return out + ")";
    }
    case Kind::wait_for: return "(wait-for " + pattern.str() + ")";
    case Kind::plan: return "(plan " + pattern.str() + ")";
    case Kind::tell: return "(tell " + pattern.str() + ")";
    case Kind::retract: return "(retract " + pattern.str() + ")";
    case Kind::fail: return "(fail)";
    default: return kind_name(kind);
  }
}

TaskNode parse_task_node(const SExpr& e, const SkillCatalog& skills, const TaskNetLibrary& raps) {
  Parser p(skills, arities(raps.raps()));
  return p.node(e);
}

void TaskNetLibrary::load(const std::vector<SExpr>& forms, const SkillCatalog& skills) {
  std::map<std::string, size_t> arity = arities(raps_);
  std::map<std::string, Location> defined_here;
  for (const SExpr& f : forms) {
    auto [name, params] = signature(f);
    if (skills.find(name)) fail_at(f[1][0], "RAP '" + name + "' has the name of a declared skill (" + skills.find(name)->file + ")");
    if (arity.count(name))
      fail_at(f[1][0], "RAP '" + name + "' is already defined" +
                           (defined_here.count(name) ? " at " + defined_here[name].str() : std::string()));
    arity[name] = params.size();
    defined_here[name] = f.where;
  }
  Parser p(skills, arity);
  std::vector<RapDef> added;
  for (const SExpr& f : forms) {
    RapDef r;
    std::tie(r.name, r.params) = signature(f);
    r.where = f.where;
    for (size_t i = 2; i < f.size(); ++i) {
      const SExpr& c = f[i];
      if (c.head() == "method") r.methods.push_back(method(c, r.methods.size(), p, r.params));
      else if (c.head() == "succeed") {
        if (!r.succeed.empty()) fail_at(c, "a RAP has one (succeed ...) test");
        if (c.size() < 2) fail_at(c, "(succeed ...) needs at least one pattern");
        for (size_t k = 1; k < c.size(); ++k) {
          if (!c[k].is_list() || c[k].items.empty()) fail_at(c[k], "a succeed pattern is a list such as (at ?place)");
          r.succeed.push_back(c[k]);
        }
      } else
        fail_at(c, "expected (method ...) or (succeed ...) in define-rap, found " + c.str().substr(0, 60));
    }
    if (r.methods.empty()) fail_at(f, "RAP '" + r.name + "' has no (method ...)");
    added.push_back(std::move(r));
  }
  for (RapDef& r : added) raps_.push_back(std::move(r));
}

void TaskNetLibrary::load_text(std::string_view text, const std::string& file, const SkillCatalog& skills) {
  load(read_all(text, file), skills);
}

void TaskNetLibrary::load_file(const std::string& path, const SkillCatalog& skills) { load(read_file(path), skills); }

const RapDef* TaskNetLibrary::find(const std::string& name) const {
  for (const RapDef& r : raps_)
    if (r.name == name) return &r;
  return nullptr;
}

}  // namespace fovea::seq
