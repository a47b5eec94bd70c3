#pragma once
// geometry.gaze — gaze holding: turns the PTU towards the tracked person (paper §4.4).
//
// Inputs:   blobs (blobs, trigger)  the tracked person (track.color_blob)
//           ptu   (ptu_state, latest, optional)  reference capture: the PTU position when the
//                 frame carries no capture pose
// Outputs:  cmd (ptu_cmd)  a relative pan/tilt increment (rad; pan > 0 left, tilt > 0 up,
//                          REP 103) on every frame with a person; nothing without one
// Params:   robot (path, required)  robot description: the camera's intrinsics give the field of view
//           camera (left|right, default left)  the camera whose image the blobs come from
//           gain (number 0..2, default 1, dynamic)  fraction of the increment commanded
//           deadband (rad 0..0.5, default 0.01, dynamic)  an axis whose increment is smaller
//                  gets 0 (the PTU does not chase pixel noise)
//           tilt (bool, default true, dynamic)  false: pan only
//           color (string, default "person")  which blob to follow ("" = any; the largest)
//           reference (ptu|capture, default ptu, dynamic)  ptu: the paper's relative increment,
//                  added to wherever the PTU is when the command arrives; capture: an absolute
//                  target, the frame's capture pan/tilt + gain·α (without a capture pose: the
//                  latest `ptu` input; without either, the relative command). While the PTU moves, the frames in flight
//                  each ask for the same increment again and the relative law overshoots; the
//                  capture reference asks for the same place instead
// Events:   none
//
// The paper's law: field of view γ = 2·arctan(ccd/(2f)) per axis, here γ_x = 2·atan(w/(2·fx))
// and γ_y = 2·atan(h/(2·fy)) from the intrinsics; increment α_x = (x_B/2 − x)/x_B · γ_x with x_B
// the image width and x the person's centroid, α_y = (y_B/2 − y)/y_B · γ_y. A person left of
// the image centre gives α_x > 0, a pan to the left; above the centre α_y > 0, a tilt up. The law is
// linear in the offset: it equals the exact angle atan(offset/f) at the border and commands up to
// 10 % less near the centre (B21, 61° field), which the next frames make up.

#include "engine/node.hpp"
#include "robot/robot_description.hpp"

namespace fovea::ops {

class GazeController final : public Node {
 public:
  static constexpr In<Blobs> kBlobs{0};
  static constexpr In<PtuState> kPtu{1};
  static constexpr Out<PtuCmd> kCmd{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void update(const Params& p) override;
  void process(Context& ctx) override;

 private:
  void read(const Params& p);
  bool from_capture_ = false;
  double width_ = 640, height_ = 480, fov_x_ = 1, fov_y_ = 1;
  double gain_ = 1, deadband_ = 0.01;
  bool tilt_ = true;
  std::string color_;
};

}  // namespace fovea::ops
