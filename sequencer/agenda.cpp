#include "sequencer/agenda.hpp"

#include <algorithm>
#include <cstdio>

namespace fovea::seq {

namespace {

std::string bindings_text(const Bindings& b) {
  std::string out;
  for (const auto& [var, value] : b) out += (out.empty() ? "" : " ") + var + "=" + value.str();
  return out;
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

}  // namespace

Agenda::Agenda(const TaskNetLibrary& raps, const SkillCatalog& skills, KnowledgeBase& kb, PlannerService* planner,
               AgendaOptions options)
    : raps_(raps), skills_(skills), kb_(kb), planner_(planner), options_(options) {}

// ---- the outside ----

int Agenda::add(const SExpr& call) {
  TaskNode node = parse_task_node(call, skills_, raps_);
  if (node.kind != TaskNode::Kind::call || !node.label.empty())
    throw SyntaxError(call.where,
                      "an agenda entry is a call of a RAP or skill, e.g. (goto-object b1), not " + call.str());
  if (auto v = unbound_variable(call, {}))
    throw SyntaxError(call.where, "an agenda entry is ground; " + *v + " is a variable");
  owned_nodes_.push_back(std::make_unique<TaskNode>(std::move(node)));
  const int id = create(0, owned_nodes_.back().get(), std::make_shared<Bindings>());
  Task& t = task(id);
  t.what = t.node->describe();
  trace_.add({TraceEntry::Kind::state, now_, id, 0, TaskState::pending, t.what, ""});
  entries_.push_back(id);
  to_start_.push_back(id);
  pending_input_.added.push_back(call);
  return id;
}

void Agenda::cancel(int id) {
  to_cancel_.push_back(id);
  pending_input_.cancelled.push_back(id);
}

std::vector<AgendaCommand> Agenda::step(double now, const std::vector<AgendaEvent>& events) {
  now_ = now;
  pending_input_.now = now;
  pending_input_.events = events;
  inputs_.push_back(std::move(pending_input_));
  pending_input_ = {};
  out_.clear();
  started_this_step_ = 0;
  planned_this_step_.clear();
  for (const AgendaEvent& e : events) {
    trace_.add({TraceEntry::Kind::event, now_, 0, 0, TaskState::pending, e.str(), ""});
    deliver(e);
    run_ready();
  }
  // Snapshots of the ids: finishing one task may create others, which wait for the next step.
  std::vector<int> ids;
  for (const auto& [id, t] : tasks_)
    if (t.state == TaskState::running && t.node && t.node->kind == TaskNode::Kind::plan && t.children.empty() &&
        std::find(planned_this_step_.begin(), planned_this_step_.end(), id) == planned_this_step_.end())
      ids.push_back(id);
  for (int id : ids) poll_planner(id);
  run_ready();
  ids.clear();
  for (const auto& [id, t] : tasks_)
    if (t.state == TaskState::running && t.deadline && *t.deadline <= now_ && t.children.empty()) ids.push_back(id);
  for (int id : ids) expire(id);
  run_ready();
  for (int id : std::exchange(to_cancel_, {}))
    if (tasks_.count(id)) halt(id);
  run_ready();
  for (int id : std::exchange(to_start_, {}))
    if (task(id).state == TaskState::pending) {
      start(id);
      run_ready();
    }
  return std::move(out_);
}

std::vector<AgendaCommand> Agenda::replay(const std::vector<StepInput>& inputs) {
  std::vector<AgendaCommand> all;
  for (const StepInput& in : inputs) {
    for (const SExpr& call : in.added) add(call);
    for (int id : in.cancelled) cancel(id);
    std::vector<AgendaCommand> some = step(in.now, in.events);
    all.insert(all.end(), some.begin(), some.end());
  }
  return all;
}

TaskState Agenda::state(int id) const { return tasks_.at(id).state; }
const std::string& Agenda::reason(int id) const { return tasks_.at(id).reason; }

bool Agenda::idle() const {
  return std::all_of(entries_.begin(), entries_.end(), [&](int id) { return ended(tasks_.at(id).state); });
}

void Agenda::run_ready() {
  while (!ready_.empty()) {
    const int id = ready_.front();
    ready_.pop_front();
    if (task(id).state == TaskState::pending) start(id);  // a halted parent halted it already
  }
}

void Agenda::command(AgendaCommand c) {
  trace_.add({TraceEntry::Kind::command, now_, c.task, 0, TaskState::pending, c.str(), ""});
  out_.push_back(std::move(c));
}

// ---- task life ----

int Agenda::create(int parent, const TaskNode* node, std::shared_ptr<Bindings> env) {
  const int id = next_id_++;
  Task t;
  t.id = id;
  t.parent = parent;
  t.depth = parent ? task(parent).depth + 1 : 0;
  t.node = node;
  t.env = std::move(env);
  t.what = (node->label.empty() ? "" : node->label + " ") + node->describe();
  tasks_.emplace(id, std::move(t));
  if (parent) task(parent).children.push_back(id);
  return id;
}

void Agenda::set_state(Task& t, TaskState s, std::string reason) {
  // Reasons nest (a RAP's reason quotes each method's); a bound keeps deep failures readable
  // and their cost linear.
  constexpr size_t kMaxReason = 400;
  if (reason.size() > kMaxReason) reason = reason.substr(0, kMaxReason) + "...";
  t.state = s;
  t.reason = std::move(reason);
  trace_.add({TraceEntry::Kind::state, now_, t.id, t.depth, s, t.what, t.reason});
}

void Agenda::start(int id) {
  Task& t = task(id);
  const TaskNode& n = *t.node;
  const auto k = n.kind;
  if (t.depth > options_.max_depth || ++started_this_step_ > options_.max_starts_per_step) {
    set_state(t, TaskState::running);
    return finish(id, TaskState::failed,
                  t.depth > options_.max_depth ? "task nets nested deeper than " + std::to_string(options_.max_depth) +
                                                     " (a RAP calling itself?)"
                                               : "more than " + std::to_string(options_.max_starts_per_step) +
                                                     " tasks started in one step (a RAP calling itself?)");
  }
  if (k == TaskNode::Kind::call) return start_call(id);
  if (k == TaskNode::Kind::wait_for || k == TaskNode::Kind::plan || k == TaskNode::Kind::tell ||
      k == TaskNode::Kind::retract) {
    t.pattern = substitute(n.pattern, *t.env);
    t.what = (n.label.empty() ? "" : n.label + " ") + "(" + kind_name(k) + " " + t.pattern.str() + ")";
  }
  set_state(t, TaskState::running);
  switch (k) {
    case TaskNode::Kind::sequence:
    case TaskNode::Kind::try_in_order: {
      const int c = create(id, &n.children[0], t.env);
      return start(c);
    }
    case TaskNode::Kind::parallel:
    case TaskNode::Kind::parallel_or: {
      std::vector<int> kids;
      for (const TaskNode& child : n.children) kids.push_back(create(id, &child, t.env));
      for (int c : kids)
        if (task(id).state == TaskState::running && task(c).state == TaskState::pending) start(c);
      return;
    }
    case TaskNode::Kind::wait_for:
      if (n.timeout) t.deadline = now_ + *n.timeout;
      return;
    case TaskNode::Kind::plan: {
      if (!planner_) return finish(id, TaskState::failed, "no planner service");
      if (auto v = unbound_variable(t.pattern, {})) return finish(id, TaskState::failed, "goal has unbound " + *v);
      const double limit = n.timeout.value_or(options_.plan_time_limit_s);
      t.deadline = now_ + limit;
      t.ticket = planner_->start(t.pattern, kb_.snapshot(), limit);
      planned_this_step_.push_back(id);
      return;
    }
    case TaskNode::Kind::tell:
    case TaskNode::Kind::retract:
      if (auto v = unbound_variable(t.pattern, {}); v && k == TaskNode::Kind::tell)
        return finish(id, TaskState::failed, "fact has unbound " + *v);
      if (k == TaskNode::Kind::tell) kb_.tell(t.pattern);
      else kb_.retract(t.pattern);
      return finish(id, TaskState::succeeded);
    case TaskNode::Kind::fail: return finish(id, TaskState::failed, n.reason);
    case TaskNode::Kind::call: return;
  }
}

void Agenda::start_call(int id) {
  Task& t = task(id);
  const TaskNode& n = *t.node;
  std::vector<SExpr> args;
  std::string call = "(" + n.callee;
  std::optional<std::string> unbound;
  for (const SExpr& a : n.args) {
    args.push_back(substitute(a, *t.env));
    call += " " + args.back().str();
    if (!unbound) unbound = unbound_variable(args.back(), {});
  }
  if (!n.result_var.empty()) call += " => " + n.result_var;
  t.what = (n.label.empty() ? "" : n.label + " ") + call + ")";
  set_state(t, TaskState::running);
  if (unbound) return finish(id, TaskState::failed, "argument " + *unbound + " is not bound yet");
  if (!n.calls_rap) {
    t.skill = skills_.find(n.callee);
    t.call = next_call_++;
    command({AgendaCommand::Kind::activate, n.callee, std::move(args), t.call, id});
    if (t.skill->at_once) finish(id, TaskState::succeeded);
    return;
  }
  t.rap = raps_.find(n.callee);
  t.method_env = std::make_shared<Bindings>();
  for (size_t i = 0; i < args.size(); ++i) (*t.method_env)[t.rap->params[i]] = args[i];
  if (!t.rap->succeed.empty() && kb_.holds(t.rap->succeed, *t.method_env))
    return finish(id, TaskState::succeeded, "succeed test already true");
  next_method(id);
}

void Agenda::next_method(int id) {
  Task& t = task(id);
  Bindings params;
  for (const std::string& p : t.rap->params) params[p] = t.method_env->at(p);
  for (size_t m = 0; m < t.rap->methods.size(); ++m) {
    if (std::find(t.tried.begin(), t.tried.end(), m) != t.tried.end()) continue;
    const Method& method = t.rap->methods[m];
    std::vector<Bindings> matches = kb_.ask_all(method.context, params);
    if (matches.empty()) continue;
    t.tried.push_back(m);
    t.method_env = std::make_shared<Bindings>(std::move(matches.front()));
    trace_.add(
        {TraceEntry::Kind::method, now_, id, t.depth, TaskState::running, method.name, bindings_text(*t.method_env)});
    ready_.push_back(create(id, &method.net, t.method_env));
    return;
  }
  std::string why = t.tried.empty() ? "no method's context matches" : "no other method applies";
  for (const std::string& f : t.failures) why += "; " + f;
  finish(id, TaskState::failed, why);
}

void Agenda::finish(int id, TaskState s, std::string reason) {
  Task& t = task(id);
  set_state(t, s, std::move(reason));
  if (t.skill && t.call && !t.skill->at_once) command({AgendaCommand::Kind::deactivate, t.skill->name, {}, t.call, id});
  if (t.ticket && s != TaskState::succeeded && planner_) planner_->cancel(*t.ticket);
  t.deadline.reset();
  if (t.parent) child_done(t.parent, id);
}

bool Agenda::all_children_ended(const Task& t) const {
  return std::all_of(t.children.begin(), t.children.end(), [&](int c) { return ended(tasks_.at(c).state); });
}

void Agenda::child_done(int parent, int child) {
  Task& p = task(parent);
  const Task& c = task(child);
  if (p.state == TaskState::halting) {
    if (child == p.cleanup)
      return finish(parent, TaskState::halted, c.state == TaskState::failed ? "cleanup failed: " + c.reason : "");
    if (!p.cleanup && all_children_ended(p)) halted_or_cleanup(parent);
    return;
  }
  if (p.state != TaskState::running) return;
  const bool ok = c.state == TaskState::succeeded;
  const std::string why = c.reason.empty() ? c.what + " " + state_name(c.state) : c.reason;
  if (p.rap) {  // the method's task net ended
    const Method& m = p.rap->methods[p.tried.back()];
    if (ok && (p.rap->succeed.empty() || kb_.holds(p.rap->succeed, *p.method_env)))
      return finish(parent, TaskState::succeeded);
    p.failures.push_back(m.name + ": " + (ok ? "succeed test false after the method" : why));
    return next_method(parent);
  }
  switch (p.node->kind) {
    case TaskNode::Kind::sequence:
    case TaskNode::Kind::try_in_order: {
      const bool sequence = p.node->kind == TaskNode::Kind::sequence;
      if (ok != sequence) return finish(parent, ok ? TaskState::succeeded : TaskState::failed, ok ? "" : why);
      if (++p.next == p.node->children.size())
        return finish(parent, ok ? TaskState::succeeded : TaskState::failed,
                      ok ? "" : "every alternative failed; last: " + why);
      ready_.push_back(create(parent, &p.node->children[p.next], p.env));
      return;
    }
    case TaskNode::Kind::parallel:
    case TaskNode::Kind::parallel_or: {
      const bool any_wins = p.node->kind == TaskNode::Kind::parallel_or;
      // parallel: a failure decides; parallel-or: a success decides. The rest are halted first.
      if (!p.decided && ok == any_wins) {
        p.decided = ok ? TaskState::succeeded : TaskState::failed;
        p.decided_reason = ok ? "" : why;
        for (int other : std::vector<int>(p.children)) halt(other);
      }
      Task& q = task(parent);
      if (q.state != TaskState::running) return;  // a halted loser's report already finished it
      if (!all_children_ended(q)) return;
      if (q.decided) return finish(parent, *q.decided, q.decided_reason);
      return finish(parent, any_wins ? TaskState::failed : TaskState::succeeded,
                    any_wins ? "every branch failed; last: " + why : "");
    }
    case TaskNode::Kind::plan:  // the spliced steps ended
      return finish(parent, c.state, ok ? "" : "plan step failed: " + why);
    default: return;
  }
}

void Agenda::halt(int id) {
  Task& t = task(id);
  if (ended(t.state) || t.state == TaskState::halting) return;
  if (t.state == TaskState::pending) return finish(id, TaskState::halted, "halted before it started");
  set_state(t, TaskState::halting);
  if (t.skill && t.call && !t.skill->at_once) {
    // finish() sends the deactivate command.
    return finish(id, TaskState::halted);
  }
  if (t.ticket && t.children.empty()) return finish(id, TaskState::halted, "planner cancelled");
  for (int c : std::vector<int>(t.children)) halt(c);
  Task& again = task(id);
  if (again.state == TaskState::halting && !again.cleanup && all_children_ended(again)) halted_or_cleanup(id);
}

void Agenda::halted_or_cleanup(int id) {
  Task& t = task(id);
  const std::vector<TaskNode>* cleanup = nullptr;
  std::shared_ptr<Bindings> env = t.env;
  if (t.rap && !t.tried.empty()) {
    cleanup = &t.rap->methods[t.tried.back()].cleanup;
    env = t.method_env;
  } else if (t.node && !t.rap) {
    cleanup = &t.node->cleanup;
  }
  if (!cleanup || cleanup->empty()) return finish(id, TaskState::halted);
  t.cleanup = create(id, &cleanup->front(), env);
  start(t.cleanup);
}

// ---- inputs ----

void Agenda::deliver(const AgendaEvent& e) {
  std::vector<int> ids;
  for (const auto& [id, t] : tasks_)
    if (t.state == TaskState::running) ids.push_back(id);
  for (int id : ids) {
    Task& t = task(id);
    if (t.state != TaskState::running) continue;  // ended by an earlier delivery of this event
    if (t.skill && t.call) {
      if (e.call ? e.call != t.call : (!e.skill.empty() && e.skill != t.skill->name)) continue;
      if (e.name == kSkillFailed) {  // the glue could not activate it: refused, conflict, bad argument
        const json& why = e.payload.contains("reason") ? e.payload["reason"] : e.payload;
        finish(id, TaskState::failed,
               "skill " + t.skill->name + " not activated: " + (why.is_string() ? why.get<std::string>() : why.dump()));
        continue;
      }
      const SkillEvent* ev = t.skill->event(e.name);
      if (!ev || ev->ends == SkillEvent::Ends::none) continue;
      if (ev->ends == SkillEvent::Ends::failure) {
        finish(id, TaskState::failed, e.name + " " + e.payload.dump());
        continue;
      }
      if (!t.node->result_var.empty() && t.skill->result && t.skill->result->event == e.name) {
        const json* v = e.payload.contains(t.skill->result->field) ? &e.payload[t.skill->result->field] : nullptr;
        std::optional<SExpr> value = v ? term_from_json(*v) : std::nullopt;
        if (value && t.skill->result->first) {
          if (!value->is_list() || value->items.empty()) value.reset();
          else value = SExpr(value->items.front());
        }
        if (!value) {
          finish(id, TaskState::failed,
                 e.name + " has no usable " + t.skill->result->field + " for " + t.node->result_var);
          continue;
        }
        (*t.env)[t.node->result_var] = *value;
        t.what += " " + t.node->result_var + "=" + value->str();
      }
      finish(id, TaskState::succeeded);
    } else if (t.node && t.node->kind == TaskNode::Kind::wait_for && t.pattern.head() == e.name) {
      const std::vector<const SkillDecl*> by = skills_.declaring(e.name);
      if (by.empty()) continue;
      const std::vector<std::string>& fields = by.front()->event(e.name)->payload;
      SExpr observed = list({symbol(e.name)});
      bool complete = true;
      for (size_t i = 1; i < t.pattern.size() && complete; ++i) {
        std::optional<SExpr> v =
            e.payload.contains(fields[i - 1]) ? term_from_json(e.payload[fields[i - 1]]) : std::nullopt;
        if (v) observed.items.push_back(*v);
        complete = v.has_value();
      }
      Bindings b = *t.env;
      if (!complete || !unify(t.pattern, observed, b)) continue;
      *t.env = std::move(b);
      finish(id, TaskState::succeeded);
    }
  }
}

void Agenda::poll_planner(int id) {
  Task& t = task(id);
  std::optional<PlanResult> r = planner_->poll(*t.ticket);
  if (!r) return;
  if (r->status != PlanResult::Status::solved) {
    t.ticket.reset();  // spent
    return finish(id, TaskState::failed,
                  std::string("planner: ") + status_name(r->status) + (r->reason.empty() ? "" : ": " + r->reason));
  }
  splice_plan(id, *r);
}

void Agenda::splice_plan(int id, const PlanResult& r) {
  Task& t = task(id);
  t.ticket.reset();
  t.deadline.reset();
  std::string steps;
  auto seq = std::make_unique<TaskNode>();
  seq->kind = TaskNode::Kind::sequence;
  seq->label = "plan";
  seq->where = t.node->where;
  for (size_t i = 0; i < r.steps.size(); ++i) {
    steps += (i ? " " : "") + r.steps[i].str();
    try {
      TaskNode step = parse_task_node(r.steps[i], skills_, raps_);
      if (step.kind != TaskNode::Kind::call || unbound_variable(r.steps[i], {}))
        throw SyntaxError(r.steps[i].where, "a plan step is a ground call of a skill or RAP");
      step.label = "p" + std::to_string(i + 1);
      seq->children.push_back(std::move(step));
    } catch (const SyntaxError& e) {
      return finish(id, TaskState::failed,
                    "plan step " + std::to_string(i + 1) + " " + r.steps[i].str() + ": " + e.message());
    }
  }
  trace_.add({TraceEntry::Kind::plan, now_, id, t.depth, TaskState::running,
              "solved, " + std::to_string(r.steps.size()) + " steps: " + steps, ""});
  if (seq->children.empty()) return finish(id, TaskState::succeeded, "goal already holds");
  owned_nodes_.push_back(std::move(seq));
  start(create(id, owned_nodes_.back().get(), t.env));
}

void Agenda::expire(int id) {
  Task& t = task(id);
  if (t.node->kind == TaskNode::Kind::plan) {
    const double limit = t.node->timeout.value_or(options_.plan_time_limit_s);
    return finish(id, TaskState::failed, "planner: timeout: no plan within " + seconds(limit));
  }
  finish(id, TaskState::failed, "timeout: no " + t.pattern.str() + " within " + seconds(*t.node->timeout));
}

}  // namespace fovea::seq
