#pragma once
// The person models of this process, by person id: what `startup-person` learns and
// `follow-person <personid>` uses (DESIGN §9). The two skills are two behaviours applied one
// after the other, so the node that built the model is gone when the follower starts; the model
// outlives it here, as the object database's objects outlive a search. color.ncc_model's `store`
// puts a model in, its `person` takes one out. Thread-safe; ids are "person-1", "person-2", … in
// the order of the models stored under a new id, so a deterministic run gets the same ids.

#include <optional>
#include <string>

#include "engine/packet.hpp"

namespace fovea::ops {

class PersonModels {
 public:
  // Stores `model` under `id`, or under a fresh id when `id` is "new"; returns the id.
  static std::string put(const std::string& id, json model);
  static std::optional<json> get(const std::string& id);
  // Forgets every model (tests).
  static void clear();
};

}  // namespace fovea::ops
