#pragma once
// track.color_blob — the person's position from a colour segmentation (paper §4.1).
// color_blob.cpp: the node (tracking state, events); color_blob_search.cpp: finding the blob in
// one image (largest region, mean-shift).
//
// Inputs:   masks (mask, trigger, optional)   binary image of color.ncc_model: the centre of
//                                             gravity of the largest blob is the person (§4.1.1)
//           image (image, trigger, optional)  mono8 probability image of color.backproject: the
//                                             weighted centre of gravity in a search window
//                                             around the last position, as mean-shift (§4.1.2)
//           frame (image, trigger, optional)  with `identity`: the BGR8 frame the probability
//                                             image was computed from
//           anchor (blobs, latest, optional)  probability image, with `person`: a person box
//                                             that refines the last detection (track.hausdorff's
//                                             match, a feedback edge); the track goes on from
//                                             there, see below
// Outputs:  blobs (blobs)  per frame the person as one blob (bbox, centroid, size, eccentricity,
//                          theta, fill; color = `color`), or an empty list when not found
//           person (blobs) with `person` set: the same blob with the bbox of `person` moved as
//                          the blob's box centre moved from `region`'s (the whole person where
//                          the colour model is the shirt); in a missed frame with a track and
//                          motion constant_velocity the predicted box (coasting, size 0);
//                          empty when lost, or when `person` is not set
// Params:   mask (string, default "")  which named mask to use; "" = the first
//           min_pixels (int 1.., default 50)  smaller detections count as a miss
//           lost_frames (int 0..1000, default 5)  person.lost after more than this many misses
//           window (number 1..10, default 1.5)  probability image: search window = last box
//                  scaled by this about the predicted position
//           iterations (int 1..100, default 10)  probability image: mean-shift steps per frame
//           motion (none|constant_velocity, default none)  predict the search window's centre
//                  from the last two detections (pixels per frame); the paper has none
//           smoothing (number 0..1, default 1)  constant_velocity: each detection's velocity
//                  enters by this weight, velocity ← s·measured + (1 − s)·velocity (1: the last
//                  displacement alone; less: an exponential average that one jump of the
//                  window onto a neighbour does not turn)
//           size (support|region, default support)  probability image: the blob's box is the
//                  bounding box of the non-zero probability in the converged window
//                  ("support"; it follows whatever colour the window holds and can grow with
//                  background of the same colour), or keeps the size of `region` (the startup
//                  box), centred on the window ("region"; beyond the paper)
//           person (json [x, y, w, h] or [], default [])  the whole person's box in the startup
//                  frame, for the `person` output
//           occlusion (number 0..1, default 0)  probability image: a detection whose probability
//                  mass (sum over its box) is below this fraction of the running mean of the
//                  earlier detections' masses is a miss: the person is hidden (a discriminative
//                  model gives the occluder little) and the window coasts on the prediction
//                  instead of sliding onto the occluder (0 = off; beyond the paper)
//           redetect_mass (number 0..1, default 0)  size region: after person.lost, a detection
//                  needs at least this fraction of the mean probability mass of the detections
//                  before the loss (0 = any, the paper). Without it the occlusion test only
//                  delays the jump: once lost, the largest region of the colour anywhere is taken,
//                  however weak; with it a re-detection needs the evidence a tracked detection
//                  needs (the occlusion fraction), since there is no position to support it
//           redetect_near (bool, default false)  probability image: after person.lost, search
//                  first in the tracking window (`window` × the last box) at the position the
//                  track was predicted at in the frame it was lost (constant_velocity; else the
//                  last position), with the redetect_mass test, and the whole image only when
//                  that finds nothing; for as many frames as the loss took (lost_frames + 1)
//                  the whole image is not searched at all (beyond the paper; see "Re-detection
//                  near the loss" below)
//           identity (number 0..1, default 0)  size region, with the frame: a detection whose
//                  appearance (r–g–I histogram of its box in the frame, Bhattacharyya coefficient
//                  against a reference learnt only while the person is clearly seen) is below this
//                  fraction of the similarity the person itself has had recently is a miss, as an
//                  occlusion: the window coasts instead of following a second person of similar
//                  colour mass, unless the box at the predicted position (no mean-shift step)
//                  passes both tests; a re-detection must pass it too (0 = off; beyond the
//                  paper; operators/track/appearance.hpp)
//           identity_sampling (number 0..1e6, default 0)  size region, with the frame: the same
//                  appearance test with another yardstick: a detection whose dissimilarity
//                  1 − BC exceeds this multiple of what sampling its and the startup detection's
//                  pixels from one distribution would give, (B − 1)/8 · (1/n + 1/n_start) (B: the
//                  startup histogram's occupied bins), is someone else; no history is needed, so
//                  the first frames of a track are judged like the others. Combined with
//                  `identity`, a detection must pass both (0 = off; operators/track/appearance.hpp)
//           color (string, default "person")  the blob's color field
//           region (json [x, y, w, h] or [], default [])  probability image: the first search
//                  window (the startup region the model was built from); [] = search the whole
//                  image for the largest region, as after person.lost
// Events:   person.lost {missed, x, y}  the (lost_frames + 1)-th miss in a row; x, y = last position
//           person.found {x, y, missed}  the first detection after person.lost
//
// The anchor (beyond the paper; §4.3 says the outline tells two persons of one colour apart):
// mean-shift on a probability image slides towards a neighbour of the same colour a few pixels a
// frame, and a contour searched around colour's result goes along. With an anchor the last
// detection is moved to where the anchor's person box puts it (its box centre, less the offset
// of `person`'s centre from `region`'s) before the prediction, so each frame's mean-shift starts
// at the contour's match and the slide cannot add up over frames by more than the contour lets
// it. Only a detection of the frame before counts (no misses since: the anchor refines that
// detection), and an empty anchor (no contour match) leaves the track alone. Measured on
// TUD-Campus and PETS09-S2L1 it does worse than without (docs/person-following-eval.md, sixth
// round: the contour searched around colour drifts with it); unconnected, nothing changes.
//
// Re-detection near the loss: a person who was hidden reappears where it was hidden, while the
// largest region of the colour elsewhere in the frame is often someone else (or a ghost of
// track.foreground's stale background). The velocity is not extrapolated after the loss: the
// misses that led to it (an occluder, a window that slid) are what makes it untrustworthy, so the
// search stays at the last predicted position instead of carrying on. Every value is one the
// tracker already has: the window, the redetect_mass test, the lost_frames count.
//
// Misses are debounced here (DESIGN §7: more than five frames in a row, as in the paper), so a
// flickering segmentation never reaches the skill layer. Without a track (at the start and after
// person.lost) the probability image is searched whole: the largest connected region of non-zero
// probability seeds the window (with redetect_near, after the loss, only once the window where the
// track was lost has found nothing).

#include <optional>

#include <opencv2/core.hpp>

#include "engine/node.hpp"
#include "operators/track/appearance.hpp"

namespace fovea::ops {

class ColorBlobTracker final : public Node {
 public:
  static constexpr In<Masks> kMasks{0};
  static constexpr In<cv::Mat> kImage{1};
  static constexpr In<cv::Mat> kFrame{2};
  static constexpr In<Blobs> kAnchor{3};
  static constexpr Out<Blobs> kBlobs{0};
  static constexpr Out<Blobs> kPerson{1};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;

 private:
  std::optional<Blob> largest_blob(const cv::Mat& mask) const;
  std::optional<Blob> mean_shift(const cv::Mat& prob);
  std::optional<Blob> near_loss(const cv::Mat& prob, bool& only_here);
  void follow_anchor(Context& ctx);
  bool same_person(Context& ctx, const Blob& b);
  std::optional<Blob> at_prediction(Context& ctx, const cv::Mat& prob);
  std::optional<Blob> settle(const cv::Mat& prob, cv::Rect window, double min_mass, int steps);
  cv::Rect seed_window(const Blob& seed, const cv::Rect& frame) const;
  // The search window: the last box scaled by `window` (at least 8 px) centred on c, in the frame.
  cv::Rect tracking_window(const cv::Point2d& c, const cv::Rect& frame) const;
  void out_person(Context& ctx, const Blob& b) const;
  cv::Point2d predicted() const;
  void detected(Context& ctx, const Blob& b);
  void missed(Context& ctx);

  std::string mask_name_, color_;
  int min_pixels_ = 50, lost_frames_ = 5, iterations_ = 10;
  double window_ = 1.5, smoothing_ = 1, occlusion_ = 0, redetect_mass_ = 0;
  bool redetect_near_ = false;
  double mass_ = 0, mean_mass_ = 0;  // the last detection's probability mass, the running mean
  bool motion_ = false;
  bool fixed_size_ = false;      // size = region
  AppearanceIdentity identity_;  // the `identity` test, and this frame's candidate for it
  AppearanceIdentity::Candidate candidate_;
  std::optional<cv::Rect> start_;   // the `region` parameter
  std::optional<cv::Rect> person_;  // the `person` parameter
  // Track state: last detection, its velocity (pixels per frame) and the misses since.
  std::optional<Blob> last_;
  cv::Point2d velocity_{0, 0};
  int missed_ = 0;
  bool lost_ = false;
};

}  // namespace fovea::ops
