#pragma once
// geometry.stereo_distance — the person's distance and direction from the stereo pair (paper §4.4).
//
// Inputs:   left  (blobs, trigger)  the person in the left image (track.color_blob)
//           right (blobs, trigger)  the person in the right image, same wave
//           ptu   (ptu_state, latest, optional)  PTU position when the frames carry no capture pose
// Outputs:  goal     (goal)  relative goal for motion.control: heading (rad, > 0 left) and horizontal
//                            distance (m) of the person from the base origin
//           distance (json)  {"distance", "heading", "z" (optical depth, m), "point" [x, y, z] (base
//                            frame, m), "disparity" (px)}
//           both only when the person is in both images and the pair is consistent
// Params:   robot (path, required)  robot description: intrinsics of both cameras, baseline, mounting
//           keep_distance (m 0..20, default 0, dynamic)  set on the goal (0 = motion.control's own)
//           min_disparity (px, default 1)  smaller disparities (beyond about b·f px) are rejected
//           max_dy (px, default 8)  the two centres must lie this close to one image row
//           color (string, default "person")  which blob ("" = any; the largest)
// Events:   none
//
// z = b·f/(x_l − x_r) from the blob centres, with both centres undistorted first (the B21's lens
// moves a point 10 px at the image border, as much as the disparity at 6 m). The cameras of the
// description are parallel, so undistorted normalised coordinates are rectified ones: z = b/(x̂_l −
// x̂_r). The 3-D point in the left camera goes through the mounting chain at the capture pan and
// tilt into the base frame (REP 103), which gives the direction.

#include "engine/node.hpp"
#include "robot/robot_description.hpp"

namespace fovea::ops {

class StereoDistance final : public Node {
 public:
  static constexpr In<Blobs> kLeft{0};
  static constexpr In<Blobs> kRight{1};
  static constexpr In<PtuState> kPtu{2};
  static constexpr Out<Goal> kGoal{0};
  static constexpr Out<JsonValue> kDistance{1};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void update(const Params& p) override;
  void process(Context& ctx) override;

 private:
  RobotDescription robot_;
  double keep_distance_ = 0, min_disparity_ = 1, max_dy_ = 8;
  std::string color_;
};

}  // namespace fovea::ops
