#pragma once
// classify.objects — names blobs as objects by object-specific classifiers (paper §3.2).
//
// Inputs:   blobs (blobs, trigger)  colour blobs of one frame; the tilt is the frame's PTU tilt
//                                   (packet pose), else `default_tilt`
// Outputs:  objects (objects)       the blobs that passed one model of the object list, with their
//                                   type, and pos3d/distance/pos2d when `robot` is set and the
//                                   frame has a pose
// Params:   models       (path, required)  model base, e.g. graphs/models/objects.json
//           objects      (json, default [], dynamic)  the object list of the active command:
//                        [{"type": "ball", "color": "red"}, ...]; `notype` / `nocolor` (or a
//                        missing key) match any; [] classifies nothing
//           default_tilt (number rad, default -0.35, dynamic)  tilt for frames without a pose
//           robot        (path, default "")  robot description for the floor point of objects
// Events:   object.found {object fields}  once per classified object per frame
//
// Restrictive (the paper prefers omitting to misclassifying): a blob passes a model only when its
// colour is one of the model's and every feature the model bounds lies inside the bounds
// interpolated at the tilt; a blob that fits two models of the base is dropped as ambiguous,
// unless the object list asks for a single type (then only that model is tried). A blob with
// `part_of` (cut from a blob by blob.extract's split_solidity) is tried only when the blob it was
// cut from was not named, and a part with `rejoins` (that part with its caps put back) and the
// part it rejoins are one piece: only the first of the two named is an object. A blob that fits
// one model while a part of it fits another alone is ambiguous (one object or two?): neither it
// nor its parts are named (unless the object list asks for a single type).

#include <optional>

#include "engine/node.hpp"
#include "operators/classify/model_base.hpp"
#include "robot/robot_description.hpp"

namespace fovea::ops {

class ClassifyObjects final : public Node {
 public:
  static constexpr In<Blobs> kBlobs{0};
  static constexpr Out<Objects> kObjects{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void update(const Params& p) override;
  void process(Context& ctx) override;

  // The type a blob is classified as at this tilt, or nullopt (no model, or ambiguous).
  std::optional<std::string> classify(const Blob& blob, double tilt) const;

 private:
  void set_object_list(const json& list);
  // The one model of the whole base the blob fits at this tilt; nullptr when none or several do.
  const ObjectModel* only_fit(const Blob& blob, double tilt) const;
  // classify() with the blob's only_fit known (unused when the list names a single type).
  std::optional<std::string> classify(const Blob& blob, double tilt, const ObjectModel* fit) const;

  ModelBase base_;
  std::vector<ObjectRequest> requests_;
  const ObjectModel* single_ = nullptr;  // the list names exactly one type
  double default_tilt_ = -0.35;
  std::optional<RobotDescription> robot_;
};

}  // namespace fovea::ops
