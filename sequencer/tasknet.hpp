#pragma once
// The task-net language (DESIGN §10, the paper's figure 19; docs/sequencer.md): RAPs with methods
// chosen by context, task nets of ordering constructs and steps, checked at load time against the
// declared skills (skills/<server>/*.json) and the other RAPs.
//
//   (define-rap (goto-object ?objectid)
//     (succeed (at-object ?objectid))                     ; optional, checked before and after
//     (method (context (object ?type ?objectid ?color ?d))
//       (task-net (sequence (t1 (follow-object ?objectid))
//                           (t2 (search-object ?type ?color => ?object))
//                           (t3 (move-to-object-blind ?object ?d))))
//       (cleanup (say "goto-object aborted"))))            ; optional, runs when halted
//
// Nodes: (sequence N...), (try-in-order N...), (parallel N...), (parallel-or N...), each with an
// optional trailing (cleanup N...); a call (skill-or-rap arg... [=> ?var]); (wait-for (event
// arg...) [:timeout S]); (plan GOAL [:time-limit S]); (tell FACT); (retract PATTERN);
// (fail "reason"). Any node may carry a label: (t1 NODE).

#include <optional>
#include <string>
#include <vector>

#include "sequencer/sexpr.hpp"
#include "sequencer/skill_catalog.hpp"

namespace fovea::seq {

struct TaskNode {
  enum class Kind { sequence, try_in_order, parallel, parallel_or, call, wait_for, plan, tell, retract, fail };
  Kind kind = Kind::sequence;
  std::string label;                // "t1", or "" when the net gives none
  std::vector<TaskNode> children;   // constructs
  std::vector<TaskNode> cleanup;    // empty, or one sequence run when this node is halted
  // call
  std::string callee;
  bool calls_rap = false;
  std::vector<SExpr> args;
  std::string result_var;  // "?object" for `=> ?object`
  // wait-for: the event pattern; plan: the goal; tell / retract: the fact or pattern
  SExpr pattern;
  std::optional<double> timeout;  // wait-for :timeout, plan :time-limit (seconds)
  std::string reason;             // fail
  Location where;

  // The node as written, one line (calls and leaves), or the construct's name.
  std::string describe() const;
};

const char* kind_name(TaskNode::Kind k);

struct Method {
  std::string name;  // "method-1" unless the file names it: (method by-search ...)
  std::vector<SExpr> context;
  TaskNode net;
  std::vector<TaskNode> cleanup;  // empty or one sequence
  Location where;
};

struct RapDef {
  std::string name;
  std::vector<std::string> params;  // "?objectid"
  std::vector<SExpr> succeed;       // empty: no success test
  std::vector<Method> methods;
  Location where;
};

class TaskNetLibrary {
 public:
  // Adds every define-rap of `forms`, checking each call against `skills` and the RAPs of this
  // library (including the ones in `forms`, in any order). Throws SyntaxError at the first
  // problem, naming file:line:col; on error nothing is added.
  void load(const std::vector<SExpr>& forms, const SkillCatalog& skills);
  void load_text(std::string_view text, const std::string& file, const SkillCatalog& skills);
  void load_file(const std::string& path, const SkillCatalog& skills);

  const RapDef* find(const std::string& name) const;
  const std::vector<RapDef>& raps() const { return raps_; }

 private:
  std::vector<RapDef> raps_;
};

// Parses one node outside a RAP (plan splicing, tests); same checks as in a task net.
TaskNode parse_task_node(const SExpr& e, const SkillCatalog& skills, const TaskNetLibrary& raps);

}  // namespace fovea::seq
