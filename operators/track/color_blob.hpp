#pragma once
// track.color_blob — the person's position from a colour segmentation (paper §4.1).
//
// Inputs:   masks (mask, trigger, optional)   binary image of color.ncc_model: the centre of
//                                             gravity of the largest blob is the person (§4.1.1)
//           image (image, trigger, optional)  mono8 probability image of color.backproject: the
//                                             weighted centre of gravity in a search window
//                                             around the last position, as mean-shift (§4.1.2)
// Outputs:  blobs (blobs)  per frame the person as one blob (bbox, centroid, size, eccentricity,
//                          theta, fill; color = `color`), or an empty list when not found
// Params:   mask (string, default "")  which named mask to use; "" = the first
//           min_pixels (int 1.., default 50)  smaller detections count as a miss
//           lost_frames (int 0..1000, default 5)  person.lost after more than this many misses
//           window (number 1..10, default 1.5)  probability image: search window = last box
//                  scaled by this about the predicted position
//           iterations (int 1..100, default 10)  probability image: mean-shift steps per frame
//           motion (none|constant_velocity, default none)  predict the search window's centre
//                  from the last two detections (pixels per frame); the paper has none
//           color (string, default "person")  the blob's color field
//           region (json [x, y, w, h] or [], default [])  probability image: the first search
//                  window (the startup region the model was built from); [] = search the whole
//                  image for the largest region, as after person.lost
// Events:   person.lost {missed, x, y}  the (lost_frames + 1)-th miss in a row; x, y = last position
//           person.found {x, y, missed}  the first detection after person.lost
//
// Misses are debounced here (DESIGN §7: more than five frames in a row, as in the paper), so a
// flickering segmentation never reaches the skill layer. Without a track (at the start and after
// person.lost) the probability image is searched whole: the largest connected region of non-zero
// probability seeds the window.

#include <optional>

#include <opencv2/core.hpp>

#include "engine/node.hpp"

namespace fovea::ops {

class ColorBlobTracker final : public Node {
 public:
  static constexpr In<Masks> kMasks{0};
  static constexpr In<cv::Mat> kImage{1};
  static constexpr Out<Blobs> kBlobs{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;

 private:
  std::optional<Blob> largest_blob(const cv::Mat& mask) const;
  std::optional<Blob> mean_shift(const cv::Mat& prob) const;
  cv::Point2d predicted() const;
  void detected(Context& ctx, const Blob& b);
  void missed(Context& ctx);

  std::string mask_name_, color_;
  int min_pixels_ = 50, lost_frames_ = 5, iterations_ = 10;
  double window_ = 1.5;
  bool motion_ = false;
  std::optional<cv::Rect> start_;  // the `region` parameter
  // Track state: last detection, its velocity (pixels per frame) and the misses since.
  std::optional<Blob> last_;
  cv::Point2d velocity_{0, 0};
  int missed_ = 0;
  bool lost_ = false;
};

}  // namespace fovea::ops
