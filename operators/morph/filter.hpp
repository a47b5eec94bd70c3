#pragma once
// morph.filter — erosion, dilation, opening or closing of masks or images.
//
// Inputs:   masks (mask, trigger, optional)   named masks to filter, each on its own
//           image (image, trigger, optional)  an image to filter (any depth and channel count
//                                             OpenCV's morphology takes; per channel)
// Outputs:  masks (mask)   the filtered masks, same names and order (empty when masks was)
//           image (image)  the filtered image (empty when image was)
// Params:   op         (erode|dilate|open|close, default open, dynamic)
//           size       (int 1..99, default 3)  kernel width and height in pixels
//           shape      (rect|ellipse|cross, default ellipse)  kernel shape
//           iterations (int 1..20, default 1)  times the operation is applied
// Events:   none
//
// Opening removes specks smaller than the kernel, closing fills holes and gaps: the usual clean-up
// of colour segmentation before blob extraction. Pixels outside the image never erode or dilate
// (OpenCV's default border for morphology).

#include <opencv2/imgproc.hpp>

#include "engine/node.hpp"

namespace fovea::ops {

class MorphFilter final : public Node {
 public:
  static constexpr In<Masks> kMasksIn{0};
  static constexpr In<cv::Mat> kImageIn{1};
  static constexpr Out<Masks> kMasks{0};
  static constexpr Out<cv::Mat> kImage{1};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;

 private:
  cv::Mat apply(const cv::Mat& src) const;

  cv::Mat kernel_;
  cv::MorphTypes op_ = cv::MORPH_OPEN;
  int iterations_ = 1;
};

}  // namespace fovea::ops
