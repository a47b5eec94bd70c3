#pragma once
// The agenda interpreter's vocabulary with the outside world — events in, commands out — and its
// trace: one line per state change, command, event or method choice, in a stable text format
// (docs/sequencer.md) that golden files compare exactly.

#include <string>
#include <vector>

#include "engine/packet.hpp"
#include "sequencer/sexpr.hpp"

namespace fovea::seq {

enum class TaskState { pending, running, succeeded, failed, halting, halted };
const char* state_name(TaskState s);
inline bool ended(TaskState s) {
  return s == TaskState::succeeded || s == TaskState::failed || s == TaskState::halted;
}

// A skill event as the sequencer sees it. `skill` and `call` are optional: when the glue knows
// which activation emitted it (call id from the activate command), it says so; otherwise the
// event goes to every running activation of a skill that declares it.
struct AgendaEvent {
  std::string name;
  json payload = json::object();
  std::string skill;
  int call = 0;
  std::string str() const;  // object.reached {"id":"b1"}
};

// Sent by the skill glue (sequencer/skill_bridge.hpp) for a call it could not activate — the
// skill server refused it (a resource conflict, a bad argument, no behaviour) — with {reason}.
// It fails the step that made the call, whatever the skill declares.
inline constexpr const char* kSkillFailed = "skill.failed";

// What the robot's hw.speech heard a person say ({text, from}): the skill bridge passes every one
// on with call 0, and spoken_orders.hpp reads it as an order.
inline constexpr const char* kSpeechHeard = "speech.heard";

struct AgendaCommand {
  enum class Kind { activate, deactivate };
  Kind kind = Kind::activate;
  std::string skill;
  std::vector<SExpr> args;  // ground values, in the declaration's argument order
  int call = 0;             // activation id, echoed by events that know it
  int task = 0;
  std::string str() const;  // activate call=3 (follow-object b1) | deactivate call=3 follow-object
};

struct TraceEntry {
  enum class Kind { state, method, plan, command, event };
  Kind kind = Kind::state;
  double time = 0;
  int task = 0, depth = 0;
  TaskState state = TaskState::pending;
  std::string text, reason;
  std::string str() const;
};

class Trace {
 public:
  void add(TraceEntry e) { entries_.push_back(std::move(e)); }
  const std::vector<TraceEntry>& entries() const { return entries_; }
  std::string str() const;  // every entry, one line each
  // The lines about one task (state changes only), e.g. to assert an order of events.
  std::vector<std::string> lines_containing(const std::string& needle) const;

 private:
  std::vector<TraceEntry> entries_;
};

}  // namespace fovea::seq
