#pragma once
// The agenda interpreter's connection to the engine (DESIGN §9–10): its commands activate and
// deactivate skills on the skill server (each one an engine transaction between two frames), and
// the skills' events come back as agenda events. The object database's `kb.assert` /
// `kb.retract` events are told to the knowledge base on the way (symbolic attributes only).
//
// Single-threaded like the agenda: call execute() and take_events() from the owner's thread
// between two waves (a deterministic run's on_boundary hook); the bus handler only queues.

#include <filesystem>
#include <map>
#include <mutex>
#include <vector>

#include "engine/runtime.hpp"
#include "sequencer/agenda_trace.hpp"
#include "sequencer/kb.hpp"
#include "sequencer/skill_catalog.hpp"
#include "skills/skill_server.hpp"

namespace fovea::seq {

// The skill server's binding of a declaration: behaviour file (relative to `root`), argument
// names, and one rule per declared event (its node event `from`, else the same name).
skills::SkillBinding binding_of(const SkillDecl& decl, const std::filesystem::path& root);

// A command argument as the behaviour's placeholder value: symbols → strings, numbers → numbers;
// a list of (key value) pairs → an object, e.g. ((type ball) (color red)) →
// {"type": "ball", "color": "red"}; any other list → an array (an object list stays a list of
// objects).
json skill_argument(const SExpr& arg);

class SkillBridge {
 public:
  // Declares every skill of `catalog` that has a behaviour file on `server`.
  SkillBridge(Runtime& runtime, skills::SkillServer& server, const SkillCatalog& catalog, KnowledgeBase* kb,
              const std::filesystem::path& root);
  ~SkillBridge();
  SkillBridge(const SkillBridge&) = delete;
  SkillBridge& operator=(const SkillBridge&) = delete;

  // Carries out the agenda's commands. An activation that fails (no behaviour, a conflict, a bad
  // argument) is answered at once with the event `skill.failed` {reason} for that call (the
  // agenda fails the step with the reason). An at-once skill without a behaviour (say) has
  // nothing to switch: its command is left to the caller.
  std::vector<AgendaEvent> execute(const std::vector<AgendaCommand>& commands);
  // The skills' events since the last call, as agenda events (with the call that started them;
  // events of activations the bridge did not make are dropped), after the `speech.heard` events
  // (call 0: spoken orders, see spoken_orders.hpp); database events are told to the knowledge
  // base first.
  std::vector<AgendaEvent> take_events();

 private:
  Runtime& rt_;
  skills::SkillServer& server_;
  const SkillCatalog& catalog_;
  KnowledgeBase* kb_;
  std::map<int, uint64_t> activation_of_;  // agenda call → skill server activation
  std::map<uint64_t, int> call_of_;
  std::mutex mu_;
  std::vector<Event> kb_events_;  // and speech.heard, in arrival order
  int subscription_ = 0;
};

}  // namespace fovea::seq
