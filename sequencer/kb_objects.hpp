#pragma once
// The vision object database's assertions and deletions as knowledge-base tells (DESIGN §10).
//
// `kb.assert` with payload {"id", "type", "color", ...} makes frame <id> under frame <type>
// (created under the root frame `object` when new) and sets one slot per symbolic attribute:
// strings and booleans. Numbers, arrays and objects (pos3d, bbox, distance, models) stay in the
// vision nodes: the knowledge base holds what a task net reasons about, not geometry that is stale
// a frame later. A repeated assert updates the frame; slots the new payload lacks are removed.
// `kb.retract` with {"id"} removes the frame.

#include <string>

#include "engine/packet.hpp"
#include "sequencer/kb.hpp"

namespace fovea::seq {

inline constexpr const char* kObjectRootFrame = "object";

// Applies one event. Returns "" when applied, or why not (unknown event name, missing or
// malformed id/type) — a sentence naming the payload field.
std::string apply_object_event(KnowledgeBase& kb, const std::string& event, const json& payload);

}  // namespace fovea::seq
