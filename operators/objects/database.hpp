#pragma once
// objects.database — the vision server's object database (paper §3.3): identifiers for the
// classified objects, kept while an object is seen again near where it was, with an assertion or
// retraction event for the knowledge base at every change (rules: object_database.hpp).
//
// Inputs:   objects (objects, trigger, optional)  classified objects of one frame with pos3d; the
//                                                 frame's pose gives the field of view
//           request (json, trigger, optional)     {"id": "obj-7"}: answered on `reply`
//           reset   (any, trigger, optional)      any packet empties the database
//           tick    (any, trigger, optional)      lets the node run with no classifier connected:
//                                                 the base behaviour (graphs/behaviours/robot.json)
//                                                 holds the database, so its entries outlive every
//                                                 vision skill, and wires the odometry here; a tick
//                                                 alone changes and sends nothing
// Outputs:  objects (objects)  the input objects with `id` filled in (those with a pos3d)
//           entries (json)     the whole database (array of entries) after each objects/reset wave
//           reply   (json)     the entry asked for: id, type, color, pos3d, pos2d, distance,
//                              refpoint, features; or {"id", "error": "unknown id"}
// Params:   models      (path, default "")  model base whose per-type "radius" bounds the region
//           radius      (number m, default 0.5, dynamic)  region radius of types without one
//           miss_frames (int 1..1000, default 5, dynamic)  frames in a row in view but unseen
//                       before an entry is retracted
//           robot       (path, default "")  robot description: in view = pos3d projects into the
//                       image at the frame's pose
//           fov         (number rad, default 0, dynamic)  without `robot`: in view = within ±fov/2
//                       of the camera's pan direction and `fov_range`; 0 and no robot: never in view
//           fov_range   (number m, default 6, dynamic)
// Events:   kb.assert  {id, type, color, pos3d, pos2d, distance, refpoint, features, reason}
//           kb.retract {id, type, color, pos3d, ..., reason: replaced | missed | reset}
//           kb.reset   {retracted} after a reset (the reset skill ends on it)
//
// Within a wave: reset first, then the objects, then the request (the reply sees this frame).

#include <memory>
#include <optional>

#include "engine/node.hpp"
#include "operators/objects/object_database.hpp"
#include "robot/robot_description.hpp"

namespace fovea::ops {

class ObjectsDatabase final : public Node {
 public:
  static constexpr In<Objects> kObjectsIn{0};
  static constexpr In<JsonValue> kRequest{1};
  static constexpr In<AnyPacket> kReset{2};
  static constexpr In<AnyPacket> kTick{3};
  static constexpr Out<Objects> kObjects{0};
  static constexpr Out<JsonValue> kEntries{1};
  static constexpr Out<JsonValue> kReply{2};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void update(const Params& p) override;
  void process(Context& ctx) override;

  // The database itself, for the skills' queries (find, entries, reply); outlives the node if held.
  std::shared_ptr<ObjectDatabase> database() const { return db_; }

 private:
  bool in_view(const Eigen::Vector3d& p, const Pose& pose) const;

  std::shared_ptr<ObjectDatabase> db_ = std::make_shared<ObjectDatabase>();
  std::map<std::string, double> model_radius_;
  std::optional<RobotDescription> robot_;
  double fov_ = 0, fov_range_ = 6;
};

}  // namespace fovea::ops
