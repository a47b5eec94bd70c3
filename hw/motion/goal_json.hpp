#pragma once
// Reads a `goal` from its JSON form (engine/types.hpp, docs/motion-control.md): motion.control's
// `goal` parameter, and whatever else hands goals over as JSON (control requests, scripts).
//   {"kind": "relative", "heading": rad, "distance": m}   or   {"kind": "point", "x": m, "y": m}
//   optional "keep_distance" (m, >= 0) and "max_speed" (m/s, > 0)

#include <optional>

#include "engine/types.hpp"

namespace fovea::hw {

// nullopt for {} (no goal). Throws std::invalid_argument naming the field that is wrong.
std::optional<Goal> goal_from_json(const json& j);

}  // namespace fovea::hw
