#pragma once
// color.convert — colour-space conversion of camera frames.
//
// Inputs:   image (image, trigger)  BGR8 frame
// Outputs:  image (image)           converted frame: gray → mono8; hsv → BGR8-sized HSV (OpenCV
//                                   8-bit ranges, H in 0..179); ncc → float32 two channels
//                                   (r, g) = (R, G) / (R + G + B), 0 where R + G + B = 0
// Params:   to (gray|hsv|ncc, default gray)
// Events:   none
//
// NCC chromaticity (paper §3.1, §4.1.1) removes intensity, so colours segment under changing light.

#include "engine/node.hpp"

namespace fovea::ops {

class ColorConvert final : public Node {
 public:
  static constexpr In<cv::Mat> kImage{0};
  static constexpr Out<cv::Mat> kOut{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;

 private:
  enum class Target { gray, hsv, ncc } to_ = Target::gray;
};

}  // namespace fovea::ops
