#include "sequencer/agenda_trace.hpp"

#include <cstdio>

namespace fovea::seq {

const char* state_name(TaskState s) {
  switch (s) {
    case TaskState::pending: return "pending";
    case TaskState::running: return "running";
    case TaskState::succeeded: return "succeeded";
    case TaskState::failed: return "failed";
    case TaskState::halting: return "halting";
    case TaskState::halted: return "halted";
  }
  return "?";
}

std::string AgendaEvent::str() const {
  std::string out = name;
  if (!skill.empty()) out += " skill=" + skill;
  if (call) out += " call=" + std::to_string(call);
  return out + " " + payload.dump();
}

std::string AgendaCommand::str() const {
  std::string out = (kind == Kind::activate ? "activate call=" : "deactivate call=") + std::to_string(call) + " ";
  if (kind == Kind::deactivate) return out + skill;
  out += "(" + skill;
  for (const SExpr& a : args) out += " " + a.str();
  return out + ")";
}

std::string TraceEntry::str() const {
  char head[48];
  static const char* kinds[] = {"", "method", "plan", "command", "event"};
  std::snprintf(head, sizeof head, "%8.3f %-9s ", time, kind == Kind::state ? state_name(state) : kinds[static_cast<int>(kind)]);
  std::string out = head;
  if (kind == Kind::command || kind == Kind::event) return out + text;
  out += "#" + std::to_string(task) + " " + std::string(static_cast<size_t>(2 * depth), ' ') + text;
  if (!reason.empty()) out += " -- " + reason;
  return out;
}

std::string Trace::str() const {
  std::string out;
  for (const TraceEntry& e : entries_) out += e.str() + "\n";
  return out;
}

std::vector<std::string> Trace::lines_containing(const std::string& needle) const {
  std::vector<std::string> out;
  for (const TraceEntry& e : entries_)
    if (std::string line = e.str(); line.find(needle) != std::string::npos) out.push_back(line);
  return out;
}

}  // namespace fovea::seq
