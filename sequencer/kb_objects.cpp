#include "sequencer/kb_objects.hpp"

namespace fovea::seq {

namespace {

// Ids arrive as strings or integers from objects.database; both name a frame.
std::string frame_name(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer()) return std::to_string(v.get<int64_t>());
  return {};
}

}  // namespace

std::string apply_object_event(KnowledgeBase& kb, const std::string& event, const json& payload) {
  if (event != "kb.assert" && event != "kb.retract") return "event '" + event + "' is not kb.assert or kb.retract";
  if (!payload.is_object()) return event + ": payload must be an object";
  const std::string id = payload.contains("id") ? frame_name(payload["id"]) : std::string();
  if (id.empty()) return event + ": payload /id must be a non-empty string or an integer";
  if (event == "kb.retract") {
    kb.remove_frame(id);
    return {};
  }
  if (!payload.contains("type") || !payload["type"].is_string() || payload["type"].get<std::string>().empty())
    return event + ": payload /type must be a non-empty string";
  const std::string type = payload["type"].get<std::string>();
  if (type == id) return event + ": payload /type equals /id '" + id + "'";
  if (!kb.has_frame(kObjectRootFrame)) kb.define_frame(kObjectRootFrame);
  if (!kb.has_frame(type)) kb.define_frame(type, kObjectRootFrame);
  try {
    kb.define_frame(id, type);
  } catch (const KbError& e) {
    return event + ": " + e.what();
  }
  for (const auto& [key, value] : payload.items()) {
    if (key == "id" || key == "type") continue;
    if (value.is_string()) kb.set_slot(id, key, symbol(value.get<std::string>()));
    else if (value.is_boolean()) kb.set_slot(id, key, symbol(value.get<bool>() ? "true" : "false"));
  }
  // Attributes an earlier assert gave and this one lacks are gone (the object changed colour...).
  for (const KbSnapshot& s = kb.snapshot(); const SExpr& f : s.facts) {
    if (f.size() != 3 || !f[1].is_symbol(id) || f.head() == "isa") continue;
    const std::string slot_name(f.head());
    const json* v = payload.contains(slot_name) ? &payload[slot_name] : nullptr;
    if (!v || !(v->is_string() || v->is_boolean())) kb.remove_slot(id, slot_name);
  }
  return {};
}

}  // namespace fovea::seq
