#pragma once
// track.foreground — what moves in front of a still camera: a running-average background and the
// pixels that differ from it (beyond the paper: a motion channel for the colour tracker).
//
// Inputs:   image  (image, trigger)           BGR8 or mono8 frame
//           weight (image, trigger, optional) mono8, the frame's size (color.backproject's
//                                             probability image): passed on where the frame is
//                                             foreground, 0 elsewhere
//           roi    (blobs, latest, optional)  compute (and learn) only inside the first blob's
//                                             bbox scaled by `roi_scale` and grown by
//                                             `roi_margin` (operators/track/work_window.hpp), 0
//                                             outside: a feedback edge from the tracker; absent
//                                             or empty: the whole frame
// Outputs:  mask  (image)  mono8: 255 where |grey − background| > threshold, dilated by `dilate`
//           image (image)  mono8: `weight` inside the mask (without weight: the mask)
// Params:   alpha     (number 0..1, default 0.05, dynamic)  background learning rate per frame
//                     (background ← (1 − α)·background + α·grey, foreground pixels at α/4)
//           threshold (number 0..255, default 18, dynamic)  grey-level difference of foreground
//           dilate    (int 0..50, default 2, dynamic)  disk radius (px) the foreground grows by
//           roi_scale (number 1..20, default 3, dynamic), roi_margin (int 0..1000, default 16,
//                     dynamic)  the roi window
//           region    (json [x, y, w, h] or [], default [])  the startup region: the person
//                     stands there in the first frame, so the background behind it is unknown.
//                     Its pixels count as foreground until the roi's box (the tracked person)
//                     has left them; then their background is that frame's grey (beyond the
//                     paper; without it the person's startup place is background and the person
//                     is foreground only once it has walked its own width away)
// Events:   none
//
// Why: the r–g chromaticity of the paper cannot tell dark or grey clothes from a grey street or
// wall (both sit near (1/3, 1/3)), so on real sequences the probability image lights up the
// background and mean-shift drifts onto it. Gated by what moves, the same probability image keeps
// the person and drops the static background. Only for a camera that stands still while it
// tracks (the robot's PTU holds, or the evaluation sequences); the first frame is the
// background, so the first frame's mask is empty and a person who was standing there leaves a
// fading ghost for about 1/α frames. With a roi the background outside the window is not
// learnt: it keeps what it learnt when the window was last there (the first frame's, else).

#include <optional>

#include "engine/node.hpp"

namespace fovea::ops {

class Foreground final : public Node {
 public:
  static constexpr In<cv::Mat> kImage{0};
  static constexpr In<cv::Mat> kWeight{1};
  static constexpr In<Blobs> kRoi{2};
  static constexpr Out<cv::Mat> kMask{0};
  static constexpr Out<cv::Mat> kOut{1};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void update(const Params& p) override;
  void process(Context& ctx) override;

 private:
  double alpha_ = 0.05, threshold_ = 18;
  int dilate_ = 2, roi_margin_ = 16;
  double roi_scale_ = 3;
  cv::Mat background_;  // CV_32F grey
  cv::Mat known_;       // mono8: 255 where background_ has been seen (outside the startup region)
  std::optional<cv::Rect> start_;
};

}  // namespace fovea::ops
