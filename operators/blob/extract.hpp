#pragma once
// blob.extract — connected regions of colour masks with the paper's shape features (§3.2,
// DESIGN §13).
//
// Inputs:   masks (mask, trigger)  named 0/255 masks (color.threshold, morph.filter)
// Outputs:  blobs (blobs)          the regions of every mask, largest first (then the parts of
//                                  `split_solidity`)
// Params:   min_size     (int ≥ 1, default 20, dynamic)  smallest blob kept (pixels)
//           max_size     (int ≥ 0, default 0 = no limit, dynamic)  largest blob kept (pixels)
//           max_blobs    (int ≥ 0, default 0 = all, dynamic)  keep the largest N over all masks
//           edge_margin  (int ≥ 0, default 0 = keep all, dynamic)  drop blobs whose bounding box
//                        comes within this many pixels of the mask's edge: an object cut by the
//                        image border leaves a fragment whose size, realsize and shape are not the
//                        object's (half a trashcan is a slim cylinder), so a restrictive classifier
//                        must not see it
//           foot_rows    (int ≥ 0, default 0 = off, dynamic)  drop blobs with pixels of another
//                        mask in the `foot_rows` rows under their lowest pixel in at least a
//                        third of their columns: the object stands behind another one that hides
//                        its foot, so realsize (from the floor point under the foot) and shape are
//                        not its own (the top of a trashcan behind another is a square block).
//                        Less contact (a bottle's neck under a block's corner) is not a hidden foot
//           side_cols    (int ≥ 0, default 0 = off, dynamic)  drop blobs with pixels of another mask
//                        within this many columns beside the outermost pixel of half their rows on
//                        one side, when that mask also has pixels under the blob's foot on that side
//                        (within 2·side_cols rows): a nearer object hides that side, and what is left
//                        of the object has neither its size nor its shape (a ball's sliver beside a
//                        trashcan is a bottle)
//           cover_cols   (int ≥ 0, default 4, dynamic)  the same search beside and under a blob, kept
//                        as a feature instead of a filter: `side_cover` (below). 0 = no side_cover
//           split_solidity (number 0–1, default 0 = off, dynamic)  a blob whose solidity is below
//                        this is also cut at its notches (split.hpp) into parts, which follow every
//                        whole blob in the output with `part_of` = the index of theirs. Two objects
//                        of one colour that overlap in the image are one blob that fits no model;
//                        the parts are the objects (the nearer one whole, the farther one without
//                        what the nearer hides). Parts go through min_size and the foot rule, the
//                        rest of their blob counting as another mask (the farther part's foot is
//                        behind the nearer one); a part still below the solidity is cut again and
//                        gives way to its parts (at most three levels). A part dropped because its
//                        foot stands on the rest of the blob (a cap: a bottle's neck cut off at its
//                        shoulders) is put back on each part it stands on, as one more part with
//                        `rejoins` = that part's index (the bottle whole, when a ball of its colour
//                        beside it made the blob).
//                        The classifier names a part only when it names nothing of its blob
//           split_notch  (number ≥ 0, default 0 = off, dynamic)  a blob whose notch (below) is at
//                        least this is cut as well: two objects of one colour that overlap little
//                        are solid enough as one blob, but the notch where their outlines meet is
//                        deep for their size
//           split_depth  (number px ≥ 1, default 4, dynamic)  the shallowest notch a cut starts at
//           connectivity (4|8, default 8)
//           robot        (path, default "")  robot description (graphs/robots/b21.json): with
//                        it, frames whose pose has a tilt get `realsize`
//           camera       (left|right, default left)  the camera of the robot the masks come from
// Events:   none
//
// Features of a blob of N pixels (x right, y down, pixel centres at integer coordinates):
// * size = N; bbox = [x, y, w, h]; centroid = mean of the pixel coordinates;
// * second central moments of the pixels taken as unit squares: μ20 = var(x) + 1/12,
//   μ02 = var(y) + 1/12, μ11 = cov(x, y); λ1 ≥ λ2 their eigenvalues;
// * eccentricity = √(λ1/λ2), the major/minor axis ratio (1 = round; a w×h rectangle gives w/h,
//   a single pixel 1, a one-pixel line of length n gives n — never infinite);
// * theta = ½·atan2(2μ11, μ20 − μ02) ∈ (−π/2, π/2]: the major axis' angle from the image x axis,
//   positive towards +y (clockwise on screen); 0 for round blobs;
// * fill = w·h / N (≥ 1; 4/π for a disc); color = the mask's name;
// * solidity = N / area of the convex hull of the pixels taken as unit squares (≤ 1; 1 for a
//   rectangle, ≈ 1 for a disc), beyond the paper: two objects of one colour that overlap in the
//   image give one blob with notches where their outlines meet, which the classifier must not
//   take for one larger object (two trashcans side by side are not a balloon);
// * notch = the depth (pixels) of the outline's deepest notch under the convex hull, over √N
//   (0 for a rectangle, under 1/√N for a disc's raster; beyond the paper). The outline is read
//   from its four sides (each row's outer ends, each column's top and bottom), so holes inside the
//   blob (a trashcan's dark rim band) are no notches. A sphere's image has none: a ball merged with
//   an object of its colour, or two cylinders that overlap little (solidity near 1), has one;
// * side_cover = the largest fraction of the blob's rows whose outermost pixel on one side has
//   another mask within `cover_cols` columns, over the sides where that mask also reaches under the
//   blob's foot (so it is nearer); 0 when none does (beyond the paper). A nearer object hides that
//   side: a ball's sliver beside a trashcan has a bottle's shape and a side_cover near 1. A feature,
//   not a filter like `side_cols`: an object standing beside a nearer one in the image is still
//   itself, so only the models a sliver can imitate bound it (the bottle's);
// * realsize (m²) = N · pixel_area_at(d): the area the blob covers on a plane facing the camera at
//   the depth d of the floor point seen by the blob's bottom-centre pixel (where an object resting
//   on the floor touches it). Absent without a robot, without a tilt in the frame's pose, or when
//   that pixel looks above the horizon. Wrong for objects not resting on the floor (on a table).
// Regions, sizes, boxes and moment sums come from a run-based labelling that accumulates the sums
// per run (run_components.hpp): no label image, the same integers a pass over
// connectedComponentsWithStats' labels gives, about 100 times faster than it on the benchmark's
// masks (docs/object-recognition.md, figures). No scan or label order is exposed (OpenCV's
// depended on its thread count, DESIGN §14): blobs are sorted by size (descending), then bbox y,
// x, w, h, then mask order, then centroid.

#include <optional>

#include "engine/node.hpp"
#include "robot/robot_description.hpp"

namespace fovea::ops {

struct BlobLimits {
  int min_size = 1, max_size = 0, max_blobs = 0;  // 0 = no limit
  int connectivity = 8;
  int edge_margin = 0;     // pixels; a blob whose box comes closer to the mask's edge is dropped
  int foot_rows = 0;       // rows under a blob searched for other masks (a hidden foot); 0 = off
  int side_cols = 0;       // columns beside a blob searched for a nearer object hiding its side; 0 = off
  int cover_cols = 0;      // the same for the side_cover feature; 0 = no side_cover
  double split_below = 0;  // solidity under which a blob is also cut at its notches; 0 = off
  double split_notch = 0;  // notch from which a blob is also cut; 0 = off
  double split_depth = 4;  // pixels: the shallowest notch of a cut
};

// The features of every blob of `masks`, sorted and limited as above (no realsize).
Blobs extract_blobs(const Masks& masks, const BlobLimits& limits);

class BlobExtract final : public Node {
 public:
  static constexpr In<Masks> kMasks{0};
  static constexpr Out<Blobs> kBlobs{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void update(const Params& p) override;
  void process(Context& ctx) override;

 private:
  BlobLimits limits_;
  std::optional<RobotDescription> robot_;
  int camera_ = 0;
};

}  // namespace fovea::ops
