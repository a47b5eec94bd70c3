#pragma once
// draw.overlay — draws masks, blobs and text over a frame, for viewing and for golden images.
//
// Inputs:   image (image, trigger)            BGR8 or mono8 frame (mono8 is drawn on in colour)
//           masks (mask, trigger, optional)   masks tinted over the frame, one colour per name
//           blobs (blobs, trigger, optional)  bounding boxes, centroid crosses and colour labels
//           text  (text, trigger, optional)   lines written at the top left
// Outputs:  image (image)  BGR8 copy of the frame with the drawing
// Params:   alpha     (number 0..1, default 0.4, dynamic)  opacity of the mask tint
//           thickness (int 1..10, default 2)  line thickness of boxes and crosses
//           label     (bool, default true)  write each blob's colour name above its box
// Events:   none
//
// Colours follow the mask or blob colour name (red, green, blue, yellow, orange, magenta, cyan,
// white, black, ...); other names get a colour from a fixed palette chosen by the name, so a name
// keeps its colour from frame to frame. Drawing uses 8-connected lines without antialiasing, so
// the same input gives the same pixels on every machine.

#include "engine/node.hpp"

namespace fovea::ops {

class Overlay final : public Node {
 public:
  static constexpr In<cv::Mat> kImageIn{0};
  static constexpr In<Masks> kMasks{1};
  static constexpr In<Blobs> kBlobs{2};
  static constexpr In<Text> kText{3};
  static constexpr Out<cv::Mat> kImage{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;

 private:
  void draw_masks(cv::Mat& canvas, const Masks& masks) const;
  void draw_blobs(cv::Mat& canvas, const Blobs& blobs) const;
  static void draw_text(cv::Mat& canvas, const std::string& text);

  double alpha_ = 0.4;
  int thickness_ = 2;
  bool label_ = true;
};

}  // namespace fovea::ops
