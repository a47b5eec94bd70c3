#pragma once
// color.histogram_model — the r–g colour histogram of a person (paper §4.1.2).
//
// Inputs:   image  (image, trigger)          BGR8 frame
//           region (json, latest, optional)  a new startup region [x, y, w, h] (or {"region": [...]}):
//                                            the model is built again from the frame it arrives with
// Outputs:  model  (image)  every frame once built: the histogram as a float32 bins × bins image,
//                           row = r bin, column = g bin (bin i covers [i, i+1)/bins, the last one
//                           includes 1.0), scaled so that the fullest bin is 1
// Params:   region (json [x, y, w, h] or [], dynamic)  startup region; [] = the image's middle
//                  quarter of the width and third of the height
//           rebuild (bool, dynamic)  set to true: build the model again from the next frame
//           bins (int 4..256, default 32)  bins per axis
//           min_intensity (int 0..255, default 10)  darker pixels (mean of R, G, B) are not counted
//           surround (number 0..5, default 0)  beyond the paper: > 0 makes the model
//                  discriminative. The ring around the region out to `surround` times its width
//                  (height) on each side is the background B; each bin becomes
//                  P(region | colour) = h_R / (h_R + h_B), h = the bin's count / its area's valid
//                  pixels (1: only in the region, 0.5: as common around it, 0: only around it;
//                  empty region bins 0). Colours the person shares with the background nearby
//                  then count little.
//           intensity_bins (int 0..64, default 0)  beyond the paper: > 0 adds an intensity axis,
//                  the mean of R, G, B in this many equal bins (r–g alone cannot tell a black
//                  coat from a grey street); the model is then (intensity_bins·bins) × bins,
//                  row i·bins + r, column g (rgi_bin_index), binned by integer arithmetic
//                  (not calcHist: OpenCV's 3-D backprojection is broken, DESIGN §14)
// Events:   model.built {kind, region, bins, pixels, peak}  peak = [r, g] at the fullest bin's centre
//
// A histogram keeps every colour of the shirt, so a two-coloured shirt, front or back, is one
// model where an NCC rectangle would take in everything between the colours. The 2-D r–g
// histogram (not a 3-D colour one) also avoids OpenCV's broken 3-D backprojection (DESIGN §14).
// Scaled to a peak of 1 the backprojection is the colour's likelihood relative to the shirt's
// commonest colour, independent of the region's size.

#include "engine/node.hpp"
#include "operators/color/startup_region.hpp"

namespace fovea::ops {

// The r–g–I bin of every pixel of a BGR8 image as CV_32S: (i·bins + r)·bins + g with r = ⌊R·bins/S⌋,
// g = ⌊G·bins/S⌋ (S = B + G + R, both ≤ bins − 1) and i = ⌊S·intensity_bins/768⌋; −1 where
// S < 3·min_intensity (no meaningful chromaticity). Shared by the model and color.backproject.
cv::Mat rgi_bin_index(const cv::Mat& bgr, int bins, int intensity_bins, int min_intensity);

class HistogramModel final : public Node {
 public:
  static constexpr In<cv::Mat> kImage{0};
  static constexpr In<JsonValue> kRegion{1};
  static constexpr Out<cv::Mat> kModel{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void update(const Params& p) override;
  void process(Context& ctx) override;

 private:
  cv::Mat counts(const cv::Mat& bgr, const cv::Mat& keep, int& pixels) const;
  cv::Mat discriminative(const cv::Mat& frame, const cv::Rect& region, const cv::Mat& hist, int pixels) const;

  StartupRegion startup_;
  int bins_ = 32, min_intensity_ = 10;
  int intensity_bins_ = 0;
  double surround_ = 0;
  cv::Mat model_;  // replaced, never written in place: packets already sent share it
};

}  // namespace fovea::ops
