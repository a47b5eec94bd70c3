#pragma once
// The object database of the vision server (paper §3.3, figure 7), without the graph node around
// it: the skills and the objects.database node share this class. Thread-safe: a skill may ask
// while the node updates.
//
// Update rule for one frame of classified objects (each with pos3d, in world coordinates):
//  1. an observation of a compatible object (same type; same colour, or either colour unknown)
//     inside the circular region of a known entry (radius per type) keeps that entry's identifier
//     and moves it; the nearest compatible pairs are taken first, each entry at most once;
//  2. an observation left over, inside the region of an entry not matched this frame (so of
//     another type or colour), retracts that entry and asserts a new one in its place;
//  3. any other observation asserts a new entry;
//  4. an entry not observed while its pos3d is in the field of view counts a miss; `miss_frames`
//     misses in a row retract it. Entries out of view are left alone (their misses stay).
// Observations without pos3d cannot be placed and get no identifier. Identifiers ("obj-1",
// "obj-2", ...) are never reused, not even after reset(), so a knowledge base cannot confuse them.

#include <array>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/types.hpp"

namespace fovea {

struct DatabaseEntry {
  std::string id;
  Object object;                       // type, colour, features, pos3d, pos2d, distance; id set
  std::array<double, 3> refpoint{};    // base pose [x, y, heading] of the last observation
  int misses = 0;                      // frames in a row in view but not observed
  // {"id", "type", "color", "pos3d", "pos2d", "distance", "refpoint", "features": {blob fields}}
  json to_json() const;
};

// One assertion or retraction, in the order they happened (events kb.assert / kb.retract).
struct DatabaseChange {
  enum class Kind { assert_entry, retract_entry };
  Kind kind;
  DatabaseEntry entry;
  std::string reason;  // retractions: "replaced", "missed", "reset"; assertions: "observed"
  const char* event_name() const { return kind == Kind::assert_entry ? "kb.assert" : "kb.retract"; }
  json payload() const;  // the entry's JSON plus "reason"
};

class ObjectDatabase {
 public:
  struct Settings {
    double default_radius = 0.5;                // m, for types without their own
    std::map<std::string, double> radius;       // per type (the model base's "radius")
    int miss_frames = 5;
  };
  using InView = std::function<bool(const Eigen::Vector3d& world_point)>;

  ObjectDatabase() = default;
  explicit ObjectDatabase(Settings settings) : settings_(std::move(settings)) {}
  void set_settings(Settings settings);

  // One frame: fills the identifiers into `observed`, updates pos2d of every entry from `pose`
  // (the robot's current pose), and returns the changes in order.
  std::vector<DatabaseChange> observe(Objects& observed, const InView& in_view, const Pose& pose);
  // Empties the database; every entry is retracted ("reset"), in identifier order.
  std::vector<DatabaseChange> reset();

  // ---- queries (the skills' C++ API) ----
  std::optional<DatabaseEntry> find(const std::string& id) const;
  std::vector<DatabaseEntry> entries() const;  // in identifier order
  json to_json() const;                        // array of entries
  // A request {"id": "obj-7"} → the entry's JSON, or {"id", "error": "unknown id"}.
  json reply(const json& request) const;

 private:
  double radius_of(const std::string& type) const;
  DatabaseEntry& assert_new(const Object& o, const Pose& pose, std::vector<DatabaseChange>& changes);

  mutable std::mutex mu_;
  Settings settings_;
  std::map<int, DatabaseEntry> entries_;  // keyed by the identifier's number: identifier order
  int next_id_ = 1;
};

}  // namespace fovea
