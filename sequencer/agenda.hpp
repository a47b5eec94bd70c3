#pragma once
// The agenda interpreter (DESIGN §10): runs RAP task nets by stepping on the engine clock.
//
// One call `step(now, events) → commands` does everything: deliver skill events (an ending event
// finishes the step that activated the skill), poll the planner, expire timeouts, start new agenda
// entries, and propagate every consequence (next step of a sequence, next method of a RAP, halting
// the losers of a parallel-or and running their clean-up) until nothing more can happen at `now`.
// No threads, no wall clock: the same inputs give the same commands and the same trace, which is
// what makes a scenario reproducible and a trace a golden file.
//
// Task states: pending → running → succeeded | failed (reason); running → halting → halted when a
// parent aborts the branch (halting lasts while the branch's clean-up steps run, possibly many
// steps). A RAP call is one task: it selects a method whose context matches the knowledge base,
// runs the method's task net as its child and, if that fails, the next applicable method, before
// the failure propagates.

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sequencer/agenda_trace.hpp"
#include "sequencer/kb.hpp"
#include "sequencer/planner_service.hpp"
#include "sequencer/tasknet.hpp"
#include "sequencer/term.hpp"

namespace fovea::seq {

struct AgendaOptions {
  double plan_time_limit_s = 10;  // for (plan ...) without :time-limit
  // Guards against a RAP that calls itself without waiting for anything: a task deeper than
  // this, or started after this many others in the same step, fails instead of recursing.
  int max_depth = 100;
  int max_starts_per_step = 10000;
};

// What a step got from outside, for replay: entries added and cancelled before it, then events.
struct StepInput {
  double now = 0;
  std::vector<SExpr> added;
  std::vector<int> cancelled;
  std::vector<AgendaEvent> events;
};

class Agenda {
 public:
  Agenda(const TaskNetLibrary& raps, const SkillCatalog& skills, KnowledgeBase& kb, PlannerService* planner = nullptr,
         AgendaOptions options = {});

  // Queues a call of a RAP or a skill, e.g. (goto-object b1), started by the next step; returns
  // its task id. Throws SyntaxError when the call names nothing declared or has the wrong arity.
  int add(const SExpr& call);
  // Halts a task (and its branch) at the next step.
  void cancel(int task);

  std::vector<AgendaCommand> step(double now, const std::vector<AgendaEvent>& events = {});

  TaskState state(int task) const;
  const std::string& reason(int task) const;
  // A variable of a top-level entry's call after it ran, e.g. the result of a skill entry.
  bool idle() const;  // every entry has ended
  const Trace& trace() const { return trace_; }
  const std::vector<StepInput>& inputs() const { return inputs_; }
  // Feeds recorded inputs to this (fresh) agenda; returns every command it gave.
  std::vector<AgendaCommand> replay(const std::vector<StepInput>& inputs);

 private:
  struct Task {
    int id = 0, parent = 0, depth = 0;
    const TaskNode* node = nullptr;
    std::shared_ptr<Bindings> env;  // the method's variables, shared by its steps
    TaskState state = TaskState::pending;
    std::string reason, what;
    std::vector<int> children;
    size_t next = 0;  // sequence / try-in-order: index of the running child
    // RAP call: the RAP, the methods tried so far and why they failed, the method's own variables
    const RapDef* rap = nullptr;
    std::vector<size_t> tried;
    std::vector<std::string> failures;
    std::shared_ptr<Bindings> method_env;
    // skill call
    const SkillDecl* skill = nullptr;
    int call = 0;
    // wait-for and plan
    std::optional<double> deadline;
    SExpr pattern;
    std::optional<PlanTicket> ticket;
    // parallel / parallel-or: the outcome decided while the other branches halt
    std::optional<TaskState> decided;
    std::string decided_reason;
    int cleanup = 0;  // the clean-up task while halting
  };

  int create(int parent, const TaskNode* node, std::shared_ptr<Bindings> env);
  Task& task(int id) { return tasks_.at(id); }
  void set_state(Task& t, TaskState s, std::string reason = {});
  void start(int id);
  void start_call(int id);
  void start_skill(int id);
  void next_method(int id);
  void finish(int id, TaskState s, std::string reason = {});
  void child_done(int parent, int child);
  void halt(int id);
  void halted_or_cleanup(int id);
  bool all_children_ended(const Task& t) const;
  void deliver(const AgendaEvent& e);
  void poll_planner(int id);
  void splice_plan(int id, const PlanResult& r);
  void expire(int id);
  void command(AgendaCommand c);
  // Starts what became ready: a sequence's next step, a RAP's next method. Queued rather than
  // started from inside the finishing child, so the C++ stack stays as deep as the task tree.
  void run_ready();

  const TaskNetLibrary& raps_;
  const SkillCatalog& skills_;
  KnowledgeBase& kb_;
  PlannerService* planner_;
  AgendaOptions options_;
  std::map<int, Task> tasks_;
  std::vector<int> entries_, to_start_, to_cancel_;
  std::deque<int> ready_;
  std::vector<std::unique_ptr<TaskNode>> owned_nodes_;  // agenda entries and spliced plans
  std::vector<AgendaCommand> out_;
  std::vector<StepInput> inputs_;
  StepInput pending_input_;
  Trace trace_;
  double now_ = 0;
  int next_id_ = 1, next_call_ = 1, started_this_step_ = 0;
  // Plan tasks started during this step: polled from the next step on, so whether a result is
  // seen never depends on how fast the planner thread ran (a deterministic caller waits for the
  // jobs between two steps, as AgendaSession does).
  std::vector<int> planned_this_step_;
};

}  // namespace fovea::seq
