#pragma once
// edge.canny — Canny edges of a frame, optionally only inside a region of interest.
//
// Inputs:   image (image, trigger)          mono8 or BGR8 frame (BGR is converted to grey)
//           roi   (blobs, trigger, optional) where to look: the first blob's bbox grown by
//                                            `margin` on every side (the person found by a
//                                            colour tracker, paper fig. 12); absent or an empty
//                                            list: the whole frame
// Outputs:  edges (image)  mono8, same size as the frame: 255 on an edge pixel, 0 elsewhere
//                          (also 0 everywhere outside the region of interest)
// Params:   low      (number 0..10000, default 50, dynamic)   hysteresis: weak-edge threshold
//           high     (number 0..10000, default 150, dynamic)  hysteresis: strong-edge threshold
//           aperture (int 3|5|7, default 3)  Sobel aperture
//           l2       (bool, default false)   L2 gradient magnitude instead of |dx| + |dy|
//           margin   (int 0..1000, default 16, dynamic)  pixels added around the roi box
// Events:   none
//
// The contour tracker (track.hausdorff, paper §4.2) matches edge pixels, and Canny is most of
// its time on a full frame: computing it only around the person is what makes the combination
// of fig. 12 cheap. Thresholds are gradient magnitudes in both norms: with `l2` OpenCV squares
// them and compares squared magnitudes (DESIGN §14, opencv #24241), so the same numbers mean
// the same edges up to the norm. The roi is cut with a border of aperture/2 + 1 extra pixels so
// the Sobel filter sees real neighbours, and only the roi itself is written.

#include "engine/node.hpp"

namespace fovea::ops {

class EdgeCanny final : public Node {
 public:
  static constexpr In<cv::Mat> kImage{0};
  static constexpr In<Blobs> kRoi{1};
  static constexpr Out<cv::Mat> kEdges{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;

 private:
  double low_ = 50, high_ = 150;
  int aperture_ = 3;
  bool l2_ = false;
  int margin_ = 16;
};

// The region edge.canny computes for `roi` (first blob's bbox grown by `margin`) clipped to a
// frame of `size`; the whole frame when `roi` is null or empty. Shared with tests and tools.
cv::Rect canny_region(const Blobs* roi, int margin, cv::Size size);

}  // namespace fovea::ops
