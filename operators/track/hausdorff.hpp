#pragma once
// track.hausdorff — contour tracking by the partial Hausdorff distance (paper §4.2).
//
// Inputs:   edges  (image, trigger)            mono8 edge image of the frame (edge.canny)
//           region (blobs, trigger, optional)  (re)initialises the model from the edge pixels
//                                              inside the first blob's bbox (a startup region)
//           roi    (blobs, trigger, optional)  search only translations that put the model's
//                                              centre inside the first blob's bbox (colour
//                                              finds the region, contour the person: fig. 12);
//                                              absent or empty: the window around the last match
//           mask   (image, trigger, optional)  mono8: edge pixels where it is 0 never enter the
//                                              model update (dilated colour blob plus a head
//                                              rectangle, fig. 12), so the model cannot grow
//                                              without bound; also the startup model is taken
//                                              only where it is non-zero
// Outputs:  blobs    (blobs)  the person: bbox and centroid of the matched model, size = model
//                             points (with box = region: the startup box moved along, see
//                             below); an empty list in a frame without a match
//           distance (json)   {"found", "distance" (h_K at the best translation, px, or null),
//                             "translation": [dx, dy], "points": model size}
// Params:   region       (json [x, y, w, h], default [])  startup region for the first frame
//                        when no `region` packet arrives ([] = wait for one)
//           fraction     (number 0.05..1, default 0.8)  K: the k = ceil(K·n)-th smallest of the
//                        n point distances is h_K (the partial Hausdorff distance)
//           max_distance (number 0.5..30, default 4, dynamic)  h_K above this is no match
//           delta        (number 0..30, default 2, dynamic)  eq. 3: the new model is the edge
//                        pixels within delta of the matched model
//           search       (int 1..200, default 16, dynamic)  translations tried: |dx|, |dy| ≤
//                        search around the predicted position
//           predict      (bool, default false)  predict the position with the last translation
//                        (constant velocity) instead of "where it was"; after m frames without a
//                        match, m + 1 times that translation (the person walks on while occluded)
//           min_points   (int 1..100000, default 20)  a model with fewer points is not updated
//                        (the matched one is kept) and a region with fewer does not initialise
//           max_points   (int 0..1000000, default 800, dynamic)  the model keeps at most this
//                        many points, evenly thinned in raster order (0 = all): the search time
//                        grows with the model, and a person at 640×480 gives thousands of edges
//           lost_after   (int 1..1000, default 5)  frames in a row without a match before
//                        person.lost
//           roi_search   (int 0..200, default 0, dynamic)  0: with a roi, every translation that
//                        puts the model's centre inside the roi box; > 0: the translations
//                        within ±roi_search of the one that puts the reported box's centre (box
//                        = region: the moved startup box; else the model's) on the roi box's
//                        centre — colour says roughly where, the contour refines; nearest to
//                        the prediction first either way
//           box          (model|region, default model)  what the blob reports: "model" the
//                        bounding box and centroid of the matched model's points; "region" the
//                        startup region moved by every match's translation since (its centre as
//                        centroid) — the person's box, when the masked model holds only part of
//                        the outline (a model's box shrinks to its edges; the person's does not)
// Events:   person.lost  {frames, x, y}: no match for more than lost_after frames in a row
//           person.found {distance, x, y}: the first match after person.lost
//
// The search (DESIGN §14): "h_K(g) ≤ max_distance" holds exactly when at least k translated
// model points land on the edge image dilated by the disk of radius max_distance, so a first
// test counts hits on that binary image per translation and stops a translation as soon as more
// than n − k points have missed (early rejection). On the pixel lattice h_K² is an integer sum
// of two squares, so a binary search over those levels (dilations by disks of radius √s) finds
// the exact minimum without a distance transform; low levels reject fastest, so the search
// starts at a middle level over every translation. Ties go to the translation nearest the
// prediction. Everything is computed on the crop around the model and
// its search window only; pixels outside the frame hold no edge.

#include <optional>
#include <vector>

#include "engine/node.hpp"

namespace fovea::ops {

// One translation search: the best translation of `model` onto `edges` among `translations`
// (tried in that order; ties keep the earlier one), or nullopt when none has h_K ≤ max_distance.
struct HausdorffMatch {
  cv::Point translation;
  double distance = 0;  // h_K
};
std::optional<HausdorffMatch> best_translation(const std::vector<cv::Point>& model, const cv::Mat& edges,
                                               const std::vector<cv::Point>& translations, double fraction,
                                               double max_distance);
// k = ceil(fraction · n), at least 1: the rank of the partial Hausdorff distance.
size_t hausdorff_rank(size_t n, double fraction);
// Every translation with |dx|, |dy| ≤ radius around `centre`, nearest to it first (then by dy, dx).
std::vector<cv::Point> spiral_translations(cv::Point centre, int radius);
// At most max_points of pts, evenly spaced by index (0 = all).
std::vector<cv::Point> thin_out(std::vector<cv::Point> pts, size_t max_points);
// Eq. 3: edge pixels (non-zero in `edges`, and in `mask` when given) within `delta` of a model point.
std::vector<cv::Point> edge_points_near(const std::vector<cv::Point>& model, const cv::Mat& edges, const cv::Mat* mask,
                                        double delta);

class TrackHausdorff final : public Node {
 public:
  static constexpr In<cv::Mat> kEdges{0};
  static constexpr In<Blobs> kRegion{1};
  static constexpr In<Blobs> kRoi{2};
  static constexpr In<cv::Mat> kMask{3};
  static constexpr Out<Blobs> kBlobs{0};
  static constexpr Out<JsonValue> kDistance{1};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void update(const Params& p) override;
  void process(Context& ctx) override;

  const std::vector<cv::Point>& model() const { return model_; }

 private:
  void read_dynamic(const Params& p);
  bool initialise(const cv::Mat& edges, const cv::Mat* mask, const std::array<int, 4>& box);
  std::vector<cv::Point> candidates(const Blobs* roi) const;
  void report(Context& ctx, const std::optional<HausdorffMatch>& m);

  std::optional<std::array<int, 4>> start_region_;
  double fraction_ = 0.8, max_distance_ = 4, delta_ = 2;
  int search_ = 16, min_points_ = 20, max_points_ = 800, lost_after_ = 5, roi_search_ = 0;
  bool predict_ = false;
  bool report_region_ = false;  // box = region

  std::vector<cv::Point> model_;  // edge pixels of the last match, frame coordinates
  cv::Point velocity_{0, 0};      // last translation
  cv::Rect box_;                  // the startup region moved by the matches since (box = region)
  int misses_ = 0;
  bool lost_ = false;
};

}  // namespace fovea::ops
