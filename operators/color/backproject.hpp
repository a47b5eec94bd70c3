#pragma once
// color.backproject — the probability image of a colour histogram model (paper §4.1.2).
//
// Inputs:   image (image, trigger)  BGR8 frame
//           model (image, trigger)  r–g histogram of color.histogram_model (float32 bins × bins,
//                                   row r, column g, fullest bin 1), or its r–g–I histogram
//                                   (k·bins × bins: k intensity bins, rgi_bin_index)
//           roi   (blobs, latest, optional)  compute only inside the first blob's bbox scaled by
//                                   `roi_scale` about its centre and grown by `roi_margin`
//                                   (operators/track/work_window.hpp); 0 elsewhere. A feedback
//                                   edge from the tracker (the last frame's person); absent or
//                                   empty: the whole frame
// Outputs:  image (image)  mono8: each pixel the model's value at its (r, g) bin times 255;
//                          below `threshold`, and pixels darker than min_intensity, 0
// Params:   threshold (int 0..255, default 20, dynamic)  smaller values are removed
//           min_intensity (int 0..255, default 10)  darker pixels (mean of R, G, B) get 0
//           roi_scale (number 1..20, default 3, dynamic)  the roi box is scaled by this
//           roi_margin (int 0..1000, default 16, dynamic)  and grown by this many pixels
// Events:   none
//
// Binning is the model's (operators/color/chromaticity.hpp): cv::calcBackProject over the
// float r–g image with the same ranges calcHist used, so a pixel of the startup region gets
// exactly its own bin's value.

#include "engine/node.hpp"

namespace fovea::ops {

class Backproject final : public Node {
 public:
  static constexpr In<cv::Mat> kImage{0};
  static constexpr In<cv::Mat> kModel{1};
  static constexpr In<Blobs> kRoi{2};
  static constexpr Out<cv::Mat> kOut{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void update(const Params& p) override;
  void process(Context& ctx) override;

 private:
  int threshold_ = 20, min_intensity_ = 10, roi_margin_ = 16;
  double roi_scale_ = 3;
};

}  // namespace fovea::ops
