#pragma once
// objects.select — follows one identified object through the database's stream: the vision
// server's `track <objectid>` and `follow <objectid>` (paper §3.4). Each frame it picks the object
// with identifier `id` from objects.database's output and sends
//   * `target`: the object as a one-blob list (centroid, bbox: what geometry.gaze holds in the
//     image centre), empty when it is not seen this frame — the continuous position updates;
//   * `goal`: its direction and distance for motion.control (relative goal from its pos2d), with
//     `keep_distance` so the base stops short of it.
//
// Inputs:   objects (objects, trigger)  identified objects of a frame (objects.database `objects`)
// Outputs:  target (blobs)              the selected object, or an empty list
//           goal (goal)                 relative goal to it (only when it has a pos2d)
// Params:   id (string, dynamic) the identifier; lost_frames (integer, default 5): more missed
//           frames in a row than this ⇒ object.lost (the paper: more than five);
//           reach (m, default 0.6): object.reached once its range is at most this;
//           keep_distance (m, default 0.5) carried in the goal
// Events:   object.found {id} first sighting and every re-detection after a loss;
//           object.lost {id, missed}; object.reached {id, distance}
//
// Debounced in the node (DESIGN §7): a single missed frame is not a loss.

#include <string>

#include "engine/node.hpp"
#include "engine/types.hpp"

namespace fovea::ops {

class ObjectSelect final : public Node {
 public:
  static constexpr In<Objects> kObjects{0};
  static constexpr Out<Blobs> kTarget{0};
  static constexpr Out<Goal> kGoal{1};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void update(const Params& p) override;
  void process(Context& ctx) override;

 private:
  std::string id_;
  int64_t lost_frames_ = 5;
  double reach_ = 0.6, keep_ = 0.5;
  int64_t missed_ = 0;
  bool seen_ = false, lost_ = true, reached_ = false;
};

}  // namespace fovea::ops
