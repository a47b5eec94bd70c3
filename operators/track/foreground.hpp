#pragma once
// track.foreground — what moves in front of a still camera: a running-average background and the
// pixels that differ from it (beyond the paper: a motion channel for the colour tracker).
//
// Inputs:   image  (image, trigger)           BGR8 or mono8 frame
//           weight (image, trigger, optional) mono8, the frame's size (color.backproject's
//                                             probability image): passed on where the frame is
//                                             foreground, 0 elsewhere
// Outputs:  mask  (image)  mono8: 255 where |grey − background| > threshold, dilated by `dilate`
//           image (image)  mono8: `weight` inside the mask (without weight: the mask)
// Params:   alpha     (number 0..1, default 0.05, dynamic)  background learning rate per frame
//                     (background ← (1 − α)·background + α·grey, foreground pixels at α/4)
//           threshold (number 0..255, default 18, dynamic)  grey-level difference of foreground
//           dilate    (int 0..50, default 2, dynamic)  disk radius (px) the foreground grows by
// Events:   none
//
// Why: the r–g chromaticity of the paper cannot tell dark or grey clothes from a grey street or
// wall (both sit near (1/3, 1/3)), so on real sequences the probability image lights up the
// background and mean-shift drifts onto it. Gated by what moves, the same probability image keeps
// the person and drops the static background. Only for a camera that stands still while it
// tracks (the robot's PTU holds, or the evaluation sequences); the first frame is the
// background, so the first frame's mask is empty and a person who was standing there leaves a
// fading ghost for about 1/α frames.

#include "engine/node.hpp"

namespace fovea::ops {

class Foreground final : public Node {
 public:
  static constexpr In<cv::Mat> kImage{0};
  static constexpr In<cv::Mat> kWeight{1};
  static constexpr Out<cv::Mat> kMask{0};
  static constexpr Out<cv::Mat> kOut{1};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void update(const Params& p) override;
  void process(Context& ctx) override;

 private:
  double alpha_ = 0.05, threshold_ = 18;
  int dilate_ = 2;
  cv::Mat background_;  // CV_32F grey
};

}  // namespace fovea::ops
