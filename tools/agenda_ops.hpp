#pragma once
// The control socket's agenda.* operations (issue 8): `fovea serve GRAPH --skills DIR --tasknets
// FILE...` runs the sequencer next to the served graph, which is the skill server's base.
//   agenda.order {text} | {entry}  → {task, entry, state}  text: an order ("follow me"); entry: a call
//   agenda.list                    → [{task, entry, state, reason?}]
//   agenda.cancel {task}           → {task, entry, state, reason?}
//   agenda.trace {task?}           → [lines]           every trace line, or those about one task
//
// The agenda stays single-threaded: a stepper thread steps it on the engine clock every
// `period` seconds (skill events in, activations out through the skill bridge), and each op
// takes the same lock and steps once itself, so an order has started — and a cancel has halted —
// by the time its reply is sent.

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <stop_token>
#include <thread>

#include "engine/control_server.hpp"
#include "sequencer/agenda.hpp"
#include "sequencer/skill_bridge.hpp"

namespace fovea::cli {

class AgendaService {
 public:
  // Loads the task nets (SyntaxError: file:line:col); `catalog` and `server` outlive this.
  AgendaService(Runtime& runtime, skills::SkillServer& server, const seq::SkillCatalog& catalog,
                const std::vector<std::string>& tasknets, const std::filesystem::path& root, double period = 0.1);
  ~AgendaService();

  // Steps the agenda once at the engine clock's now: step() takes the lock, step_held() expects
  // the caller to hold it.
  void step();
  void step_held();
  void start();  // the stepper thread

  std::mutex mu;  // guards everything below, and the agenda's stepping
  seq::TaskNetLibrary raps;
  seq::KnowledgeBase kb;
  std::unique_ptr<seq::Agenda> agenda;
  std::map<int, std::string> entries;  // task → the entry as added

 private:
  Runtime& rt_;
  seq::SkillBridge bridge_;
  std::vector<seq::AgendaEvent> refused_;
  double period_;
  std::jthread stepper_;
};

void add_agenda_ops(control::ControlServer& server, AgendaService& agenda);

// What `fovea serve GRAPH --skills DIR [--tasknets FILE...]` adds: a skill server whose base is
// the served graph, the skills declared in DIR (behaviours relative to DIR's parent, the
// repository), its skill.* ops and, with task nets, the agenda and its agenda.* ops.
class ServeSequencer {
 public:
  // Throws std::runtime_error saying what is wrong (a skill file, a task net at file:line:col).
  // `graph`: the served graph as loaded (its --arg values in place), the skill server's base.
  ServeSequencer(control::ControlServer& server, Runtime& runtime, GraphSpec graph,
                 const std::filesystem::path& skills_dir, const std::vector<std::string>& tasknets);
  ~ServeSequencer();
  void start();  // after the runtime started: the agenda's stepper

 private:
  seq::SkillCatalog catalog_;
  std::unique_ptr<skills::SkillServer> skills_;
  std::unique_ptr<AgendaService> agenda_;
};

}  // namespace fovea::cli
