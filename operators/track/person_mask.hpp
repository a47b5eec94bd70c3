#pragma once
// track.person_mask — where the person's contour may be: the dilated colour blob plus a rectangle
// for the head (paper §4.3, figure 12).
//
// Inputs:   blobs   (blobs, trigger)  where colour found the person (track.color_blob: one blob;
//                                     blob.extract: every blob of the colour, when two persons
//                                     wear it and the contour is to tell them apart)
//           support (image, trigger, optional)  mono8 image of the frame's size whose non-zero
//                                     pixels are the colour segmentation (color.backproject's
//                                     probability image)
//           masks   (mask, trigger, optional)  or the segmentation as masks (color.ncc_model):
//                                     the first mask is the support; one of the two is needed
//           gate    (image, trigger, optional)  mono8, the frame's size: the head and legs
//                                     rectangles count only where it is non-zero (beyond the
//                                     paper: track.foreground's mask before a still camera, so
//                                     the rectangles' static background never enters the model)
// Outputs:  mask (image)  mono8, the frame's size: for every blob, 255 on the segmentation inside
//                         its box dilated by `dilate`, on the head rectangle above the box and on
//                         the optional legs rectangle below it; all 0 in a frame without a blob
//           roi  (blobs)  one blob: the mask's bounding box (edge.canny's `roi`), or an empty list
// Params:   dilate      (int 0..100, default 6, dynamic)  disk radius (px) the colour pixels grow by
//           head_height (number 0..3, default 0.5, dynamic)  head rectangle height / the box height
//           head_width  (number 0..3, default 0.6, dynamic)  head rectangle width / the box width,
//                       centred on the box
//           legs_height (number 0..3, default 0, dynamic)  a rectangle below the box (beyond
//                       the paper; 0 = none)
//           legs_width  (number 0..3, default 1, dynamic)  its width / the box width, centred
// Events:   none
//
// The contour model update of eq. 3 takes every edge pixel within δ of the matched model; on its
// own the model grows along background edges and never loses them. Masked by where colour says
// the person is, the update keeps only the person's outline and regenerates after a partial loss
// (the shirt is found again by colour); the head rectangle keeps the head, which has no shirt
// colour. The blob's box is usually the shirt's, so the head sits right above it.

#include "engine/node.hpp"

namespace fovea::ops {

// The node's parameters.
struct PersonMaskShape {
  int dilate = 6;
  double head_height = 0.5, head_width = 0.6, legs_height = 0, legs_width = 1;
};
// Adds one blob's part to `mask` (mono8, the support's size): the node's computation. `gate`
// (optional, mono8, the same size) limits the rectangles.
void add_person_mask(cv::Mat& mask, const Blob& blob, const cv::Mat& support, const PersonMaskShape& shape,
                     const cv::Mat* gate = nullptr);

class PersonMask final : public Node {
 public:
  static constexpr In<Blobs> kBlobs{0};
  static constexpr In<cv::Mat> kSupport{1};
  static constexpr In<Masks> kMasks{2};
  static constexpr In<cv::Mat> kGate{3};
  static constexpr Out<cv::Mat> kMask{0};
  static constexpr Out<Blobs> kRoi{1};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void update(const Params& p) override;
  void process(Context& ctx) override;

 private:
  PersonMaskShape shape_;
};

}  // namespace fovea::ops
