#pragma once
// objects.goal — the goal of `move-to-object-blind` (paper §5: the final approach is driven
// without vision): the last known position of an object, from the object database's entries,
// as a point goal for motion.control, stopping `keep_distance` short of it.
//
// Inputs:   tick (any, trigger)     anything periodic (the odometry): the node runs on it
//           entries (json, latest)  objects.database `entries` (the last ones it sent)
// Outputs:  goal (goal)             a point goal in the odometry frame, sent when the entry's
//                                   position changes (motion control takes each packet as new)
// Params:   id (string, dynamic), keep_distance (m, default 0.5, dynamic)
// Events:   object.unknown {id} once when the entries hold no such identifier (or it has no
//           position in the odometry frame)

#include <array>
#include <optional>
#include <string>

#include "engine/node.hpp"
#include "engine/types.hpp"

namespace fovea::ops {

class ObjectGoal final : public Node {
 public:
  static constexpr In<AnyPacket> kTick{0};
  static constexpr In<JsonValue> kEntries{1};
  static constexpr Out<Goal> kGoal{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;

 private:
  std::string id_;
  double keep_ = 0.5;
  std::optional<std::array<double, 2>> sent_;
  bool reported_unknown_ = false;
};

}  // namespace fovea::ops
