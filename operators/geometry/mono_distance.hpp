#pragma once
// geometry.mono_distance — the person's distance from the height of the shirt blob (paper §4.4).
//
// Inputs:   blobs (blobs, trigger)  the tracked person (track.color_blob)
//           ptu   (ptu_state, latest, optional)  PTU position when the frame carries no capture pose
// Outputs:  goal     (goal)  relative goal for motion.control: heading (rad, > 0 left) and horizontal
//                            distance (m) of the person from the base origin
//           distance (json)  {"distance", "heading", "z" (optical depth, m), "point" [x, y, z] (base
//                            frame, m), "height_px"}
// Params:   robot (path, required)  robot description: intrinsics and mounting chain
//           camera (left|right, default left)  the camera whose image the blobs come from
//           shirt_height (m 0.05..2, default 0.35, dynamic)  assumed height of the shirt (the paper: 350 mm)
//           keep_distance (m 0..20, default 0, dynamic)  set on the goal (0 = motion.control's own)
//           color (string, default "person")  which blob ("" = any; the largest)
//           stop_after (int 0..1000, default 0)  after more than this many frames in a row
//                  without the person, one goal of distance 0 (motion.control stands still: the
//                  paper's stop on person lost, track.color_blob's lost_frames); the next fix is a
//                  new goal. 0 = never (the last goal stands)
// Events:   none
//
// z = f·H/h_px, with h_px the blob's bounding-box height measured between its undistorted top and
// bottom at the centroid's column (z = H/(ŷ_bottom − ŷ_top) in normalised coordinates). It is as
// good as the assumption: a shirt of 0.6 m read as 0.35 m gives 58 % of the distance, a shirt cut
// off by the image border reads too far. docs/person-following.md has the measured figures.

#include "engine/node.hpp"
#include "robot/robot_description.hpp"

namespace fovea::ops {

class MonoDistance final : public Node {
 public:
  static constexpr In<Blobs> kBlobs{0};
  static constexpr In<PtuState> kPtu{1};
  static constexpr Out<Goal> kGoal{0};
  static constexpr Out<JsonValue> kDistance{1};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void update(const Params& p) override;
  void process(Context& ctx) override;

 private:
  RobotDescription robot_;
  int camera_ = 0;
  double shirt_height_ = 0.35, keep_distance_ = 0;
  std::string color_;
  int stop_after_ = 0, missed_ = 0;
};

}  // namespace fovea::ops
