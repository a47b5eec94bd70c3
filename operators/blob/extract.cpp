#include "operators/blob/extract.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "operators/blob/hull.hpp"
#include "operators/blob/run_components.hpp"
#include "operators/blob/split.hpp"
#include "robot/camera_geometry.hpp"

namespace fovea::ops {

namespace {

// The stable order of the header, without the centroid (known only after the moment pass).
auto coarse_key(const Blob& b) { return std::make_tuple(-b.size, b.bbox[1], b.bbox[0], b.bbox[2], b.bbox[3]); }

void set_shape(Blob& b, const RunComponent& m) {
  const double n = b.size, cx = static_cast<double>(m.sx) / n, cy = static_cast<double>(m.sy) / n;
  b.centroid = {cx, cy};
  // Central moments of unit-square pixels: each pixel adds 1/12 to the variances.
  const double mu20 = static_cast<double>(m.sxx) / n - cx * cx + 1.0 / 12;
  const double mu02 = static_cast<double>(m.syy) / n - cy * cy + 1.0 / 12;
  const double mu11 = static_cast<double>(m.sxy) / n - cx * cy;
  const double half = (mu20 + mu02) / 2, root = std::hypot((mu20 - mu02) / 2, mu11);
  const double l1 = half + root, l2 = std::max(half - root, 1.0 / 12);  // λ2 ≥ 1/12 but for rounding
  b.eccentricity = std::sqrt(l1 / l2);
  b.theta = (mu11 == 0 && mu20 == mu02) ? 0.0 : 0.5 * std::atan2(2 * mu11, mu20 - mu02);
  if (b.theta <= -std::numbers::pi / 2) b.theta += std::numbers::pi;
  b.fill = static_cast<double>(b.bbox[2]) * b.bbox[3] / n;
}

// Per column of the box [x, y, w, h], the component's lowest pixel there (−1: none).
std::vector<int> lowest_pixels(const std::vector<const ComponentRun*>& runs, const std::array<int, 4>& box) {
  std::vector<int> bottom(static_cast<size_t>(box[2]), -1);
  for (const ComponentRun* r : runs)  // rows come in order: the last run over a column is its lowest
    for (int x = r->s; x < r->e; ++x) bottom[static_cast<size_t>(x - box[0])] = r->y;
  return bottom;
}

// Whether something else hides the blob's foot: in how many of its columns `covered(x, y)` holds
// for a pixel within `rows` rows under the blob's lowest pixel of that column (`bottom`, from x0
// on). Something stands in front of the foot when that holds for a third of the blob's width, the
// foot does not show beside the contact, and the blob's bottom there is not its own (the last two
// are `own_foot_test`; a part cut from a blob skips them on the rest of its blob: that bottom is
// the straight cut, which says nothing).
//
// The foot shows when an eighth of the columns, untouched, come down to near the blob's lowest
// row: a nearer object's corner under one side of the foot, or poking up under its middle, hides
// only a corner of a whole object, whose lowest row (which realsize reads) is its own. An eighth,
// not a few: the wedge between a farther object's side and a nearer lid's slanted edge ends low
// in three or four columns.
//
// Whether the bottom is its own: an object behind another ends where the nearer one's top
// outline begins, which is straight (a block's edge) or bulges up into it (the rim of a ball, a
// cylinder, a trashcan), while a whole object that only stands on the nearer one's top in the
// image shows its own foot, which bulges down (the near half of a base ellipse, a ball's
// underside, a block's lower corner). So the contact is taken for the object's own foot when the
// bottom over the longest smooth stretch of touched columns lies on average more than kOwnFoot
// pixels below the chord between the stretch's ends.
constexpr int kFootCover = 3;
constexpr size_t kFootShows = 2;
constexpr double kOwnFoot = 1.0;
template <class Covered>
bool foot_hidden(const std::vector<int>& bottom, int x0, int rows, Covered covered, bool own_foot_test = true) {
  std::vector<size_t> touched;
  for (size_t c = 0; c < bottom.size(); ++c) {
    if (bottom[c] < 0) continue;
    const int x = x0 + static_cast<int>(c);
    bool any = false;
    for (int y = bottom[c] + 1; y <= bottom[c] + rows && !any; ++y) any = covered(x, y);
    if (any) touched.push_back(c);
  }
  if (touched.empty() || kFootCover * touched.size() < bottom.size()) return false;
  if (!own_foot_test) return true;
  // The foot shows beside the contact: w/8 untouched columns whose bottom comes down to within
  // w/8 rows of the blob's lowest one (an own foot's ellipse is about w/4 deep at 30° down).
  const int lowest = *std::max_element(bottom.begin(), bottom.end());
  const int near = std::max(2, static_cast<int>(bottom.size()) / 8);
  size_t shows = 0;
  for (size_t c = 0, t = 0; c < bottom.size(); ++c) {
    if (t < touched.size() && touched[t] == c) {
      ++t;
      continue;
    }
    shows += bottom[c] >= lowest - near;
  }
  if (shows >= std::max<size_t>(kFootShows, bottom.size() / 8)) return false;
  // The shape is read on the longest smooth stretch of touched columns (neighbours, bottoms at
  // most 2 rows apart): a steep side that touches another object beside it is no foot line.
  size_t a = 0, b = 0;
  for (size_t i = 0, start = 0; i < touched.size(); ++i) {
    if (i > 0 && (touched[i] != touched[i - 1] + 1 || std::abs(bottom[touched[i]] - bottom[touched[i - 1]]) > 2))
      start = i;
    if (i - start > b - a) a = start, b = i;
  }
  const size_t first = touched[a], last = touched[b];
  if (last - first < 2) return true;
  double below = 0;  // mean of bottom − chord over the stretch (> 0: it bulges down)
  for (size_t c = first; c <= last; ++c)
    below += bottom[c] - (bottom[first] + (bottom[last] - bottom[first]) * static_cast<double>(c - first) /
                                              static_cast<double>(last - first));
  return below / static_cast<double>(last - first + 1) <= kOwnFoot;
}

// How much of a side of the blob a nearer object hides (`side_cover`, and `side_cols`' test): the
// largest fraction of the blob's rows whose outermost pixel on one side has `covered` within `cols`
// columns beside it, over the sides where something covered also lies under the blob's lowest row
// (within `2·cols` rows, from half a width inside to half a width beyond that side): its foot is
// lower in the image, so it is nearer and the blob's side is its outline. 0 when no side is so.
// A ball behind a trashcan's edge leaves a sliver with a bottle's shape. `runs` are in the
// coordinates of a mask whose top-left pixel is `origin`; `box` is in the frame's.
template <class Covered>
double side_cover(const std::vector<const ComponentRun*>& runs, cv::Point origin, const std::array<int, 4>& box,
                  int cols, Covered covered) {
  const auto h = static_cast<size_t>(box[3]);
  std::vector<int> left(h, std::numeric_limits<int>::max()), right(h, std::numeric_limits<int>::min());
  for (const ComponentRun* r : runs) {
    const auto i = static_cast<size_t>(r->y + origin.y - box[1]);
    left[i] = std::min(left[i], r->s + origin.x);
    right[i] = std::max(right[i], r->e - 1 + origin.x);
  }
  const int bottom = box[1] + box[3] - 1, half = box[2] / 2;
  double cover = 0;
  for (const int side : {-1, 1}) {
    size_t touched = 0, rows = 0;
    for (size_t i = 0; i < h; ++i) {
      if (right[i] < left[i]) continue;
      ++rows;
      const int edge = side < 0 ? left[i] : right[i], y = box[1] + static_cast<int>(i);
      bool any = false;
      for (int d = 1; d <= cols && !any; ++d) any = covered(edge + side * d, y);
      touched += any;
    }
    const double fraction = rows == 0 ? 0.0 : static_cast<double>(touched) / static_cast<double>(rows);
    if (fraction <= cover) continue;  // the foot is looked at only for a side that would count more
    const int x0 = side < 0 ? box[0] - half : box[0] + half, x1 = side < 0 ? box[0] + half : box[0] + box[2] + half;
    bool nearer = false;
    for (int y = bottom + 1; y <= bottom + 2 * cols && !nearer; ++y)
      for (int x = x0; x < x1 && !nearer; ++x) nearer = covered(x, y);
    if (nearer) cover = fraction;
  }
  return cover;
}

// `side_cols`: a nearer object hides half of the blob's rows on one side.
template <class Covered>
bool side_hidden(const std::vector<const ComponentRun*>& runs, cv::Point origin, const std::array<int, 4>& box,
                 int cols, Covered covered) {
  return side_cover(runs, origin, box, cols, covered) >= 0.5;
}

// Whether a mask other than `own` has a pixel at (x, y) (masks of another size: where they overlap).
bool other_mask_at(const Masks& masks, size_t own, int x, int y) {
  for (size_t i = 0; i < masks.size(); ++i) {
    const cv::Mat& o = masks[i].mask;
    if (i != own && x >= 0 && y >= 0 && x < o.cols && y < o.rows && o.at<uchar>(y, x) != 0) return true;
  }
  return false;
}

// Scratch of one extract_blobs call, reused for every mask.
struct Scratch {
  std::vector<RunComponent> components;
  std::vector<ComponentRun> runs;
  std::vector<size_t> first;  // runs of component c: order[first[c] .. first[c + 1])
  std::vector<size_t> order;
};

// The runs of every component, grouped (a counting sort by component; rows stay in order).
void group_runs(Scratch& s) {
  s.first.assign(s.components.size() + 1, 0);
  for (const auto& r : s.runs) ++s.first[static_cast<size_t>(r.component) + 1];
  for (size_t c = 0; c < s.components.size(); ++c) s.first[c + 1] += s.first[c];
  s.order.resize(s.runs.size());
  std::vector<size_t> next(s.first.begin(), s.first.end() - 1);
  for (size_t i = 0; i < s.runs.size(); ++i) s.order[next[static_cast<size_t>(s.runs[i].component)]++] = i;
}

// The runs of component c, row by row.
std::vector<const ComponentRun*> runs_of(const Scratch& s, size_t c) {
  std::vector<const ComponentRun*> out;
  out.reserve(s.first[c + 1] - s.first[c]);
  for (size_t k = s.first[c]; k < s.first[c + 1]; ++k) out.push_back(&s.runs[s.order[k]]);
  return out;
}

// A blob of this mask with the parts cut from it (`split`).
struct Found {
  Blob blob;
  size_t mask;
  Blobs parts;
};

// Runs as a 0/255 mask of `size` whose top-left pixel is `origin` (in the runs' coordinates).
cv::Mat paint_runs(const std::vector<const ComponentRun*>& runs, cv::Size size, cv::Point origin) {
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  for (const ComponentRun* r : runs) m.row(r->y - origin.y).colRange(r->s - origin.x, r->e - origin.x).setTo(255);
  return m;
}

// The runs of a component as a 0/255 mask of its box grown by a pixel (findContours wants a
// background border); `origin` is the mask's top-left pixel in the frame.
cv::Mat region_mask(const std::vector<const ComponentRun*>& runs, const std::array<int, 4>& box, cv::Point& origin) {
  origin = {box[0] - 1, box[1] - 1};
  return paint_runs(runs, {box[2] + 2, box[3] + 2}, origin);
}

// Size, box, shape and solidity of a component found in a mask whose top-left pixel is `origin`.
Blob blob_of(const RunComponent& c, const std::vector<const ComponentRun*>& runs, cv::Point origin,
             const std::string& color) {
  Blob b;
  b.bbox = {c.x0 + origin.x, c.y0 + origin.y, c.x1 - c.x0, c.y1 - c.y0};
  b.size = static_cast<double>(c.n);
  b.color = color;
  set_shape(b, c);  // the moments are translation-invariant but the centroid
  b.centroid[0] += origin.x;
  b.centroid[1] += origin.y;
  const HullShape hull = hull_shape(runs, {c.x0, c.y0, c.x1 - c.x0, c.y1 - c.y0});
  b.solidity = b.size / hull.area;
  b.notch = hull.notch / std::sqrt(b.size);
  return b;
}

// Whether a blob looks like two objects of one colour: not solid, or with a deep notch.
bool to_cut(const Blob& b, const BlobLimits& limits) {
  return *b.solidity < limits.split_below || (limits.split_notch > 0 && *b.notch >= limits.split_notch);
}

// A part cut from a blob: its features and its pixels (a mask of the region's size).
struct Piece {
  Blob blob;
  cv::Mat mask;
};

// What cutting a blob gave: its parts, and its caps, the pieces dropped because their foot stands
// on the rest of the blob (a bottle's neck cut at its shoulders, or the top of a farther object
// over a nearer one).
struct Cut {
  std::vector<Piece> parts;
  std::vector<cv::Mat> caps;
};

// The largest component of `side` (a mask of the region's size, the region's top-left pixel at
// `origin` in the frame) as a part of the blob `whole`; nullopt when it is too small, its foot is
// hidden or (`side_cols`) its side. A part whose foot stands on another mask, or on the rest of
// the blob, is behind it: like a blob with a hidden foot it is dropped, the latter into `caps`
// (when given).
std::optional<Piece> side_part(const cv::Mat& side, const cv::Mat& whole, cv::Point origin, const Masks& masks,
                               size_t index, const BlobLimits& limits, std::vector<cv::Mat>* caps) {
  std::vector<RunComponent> comps;
  std::vector<ComponentRun> runs;
  run_components(side, limits.connectivity, comps, &runs);
  if (comps.empty()) return std::nullopt;
  const auto largest = static_cast<int>(
      std::max_element(comps.begin(), comps.end(), [](const auto& a, const auto& b) { return a.n < b.n; }) -
      comps.begin());
  if (comps[static_cast<size_t>(largest)].n < limits.min_size) return std::nullopt;
  std::vector<const ComponentRun*> own;
  for (const auto& r : runs)
    if (r.component == largest) own.push_back(&r);
  Piece p{blob_of(comps[static_cast<size_t>(largest)], own, origin, masks[index].name),
          paint_runs(own, side.size(), {0, 0})};
  Blob& b = p.blob;
  std::vector<int> bottom = lowest_pixels(own, {b.bbox[0] - origin.x, b.bbox[1], b.bbox[2], b.bbox[3]});
  for (int& y : bottom)
    if (y >= 0) y += origin.y;
  const auto rest = [&](int x, int y) {
    const int cx = x - origin.x, cy = y - origin.y;
    return cx >= 0 && cy >= 0 && cx < whole.cols && cy < whole.rows && whole.at<uchar>(cy, cx) != 0 &&
           p.mask.at<uchar>(cy, cx) == 0;
  };
  const auto other = [&](int x, int y) { return other_mask_at(masks, index, x, y); };
  const auto covered = [&](int x, int y) { return rest(x, y) || other(x, y); };
  if (limits.foot_rows > 0) {
    // On the rest of its blob a part stands behind it whatever the shape: that bottom is the cut.
    if (foot_hidden(bottom, b.bbox[0], limits.foot_rows, rest, false)) {
      if (caps) caps->push_back(std::move(p.mask));
      return std::nullopt;
    }
    if (foot_hidden(bottom, b.bbox[0], limits.foot_rows, covered)) return std::nullopt;
  }
  if (limits.side_cols > 0 && side_hidden(own, origin, b.bbox, limits.side_cols, other)) return std::nullopt;
  if (limits.cover_cols > 0) b.side_cover = side_cover(own, origin, b.bbox, limits.cover_cols, other);
  return p;
}

// Cuts `region` (one blob's pixels, or a part of them; a mask whose top-left pixel is `origin`)
// at its notches and adds the parts that pass the filters to `cut`, cutting those that are
// still not solid once more; false when it has no notches to cut at.
constexpr int kCutLevels = 3;
bool cut_parts(const cv::Mat& region, const cv::Mat& whole, cv::Point origin, int level, const Masks& masks,
               size_t index, const BlobLimits& limits, Cut& cut) {
  const auto sides = cut_at_notches(region, limits.split_depth);
  if (!sides) return false;
  for (const cv::Mat& side : *sides) {
    std::optional<Piece> p = side_part(side, whole, origin, masks, index, limits, &cut.caps);
    if (!p) continue;
    // A part that is cut again gives way to its own parts: one reading of each piece of the blob.
    const bool again = level + 1 < kCutLevels && to_cut(p->blob, limits);
    if (!again || !cut_parts(p->mask, whole, origin, level + 1, masks, index, limits, cut))
      cut.parts.push_back(std::move(*p));
  }
  return true;
}

// Each cap put back on the parts it stands on, as one more part: the neck of a bottle that stood
// beside a ball of its colour is cut off first (the shoulders are the deepest notches closest
// together), the bottle from the ball after, and the bottle part has no neck. A cap on a nearer
// object gives a part of no object's shape, which the classifier does not name.
void rejoin_caps(Cut& cut, const cv::Mat& whole, cv::Point origin, const Masks& masks, size_t index,
                 const BlobLimits& limits) {
  const size_t leaves = cut.parts.size();
  const int area = cv::countNonZero(whole);
  for (const cv::Mat& cap : cut.caps)
    for (size_t i = 0; i < leaves; ++i) {
      const cv::Mat& piece = cut.parts[i].mask;
      const int h = piece.rows;
      if (cv::countNonZero(cap.rowRange(0, h - 1) & piece.rowRange(1, h)) == 0) continue;  // not on it
      const cv::Mat joined = piece | cap;
      if (cv::countNonZero(joined) == area) continue;  // the blob itself, read already
      if (std::optional<Piece> p = side_part(joined, whole, origin, masks, index, limits, nullptr)) {
        p->blob.rejoins = static_cast<int>(i);  // an index into cut.parts until the parts are sorted
        cut.parts.push_back(std::move(*p));
      }
    }
}

// The parts in the output's order (largest first), `rejoins` counted among them.
Blobs sorted_parts(Cut& cut) {
  std::vector<size_t> order(cut.parts.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const Blob &p = cut.parts[a].blob, &q = cut.parts[b].blob;
    return std::tuple(coarse_key(p), p.centroid[1], p.centroid[0]) <
           std::tuple(coarse_key(q), q.centroid[1], q.centroid[0]);
  });
  std::vector<int> rank(order.size());
  for (size_t k = 0; k < order.size(); ++k) rank[order[k]] = static_cast<int>(k);
  Blobs out;
  for (size_t k : order) {
    Blob& part = cut.parts[k].blob;
    if (part.rejoins) part.rejoins = rank[static_cast<size_t>(*part.rejoins)];
    out.push_back(std::move(part));
  }
  return out;
}

// The blobs of one mask that pass the filters (at most `max_blobs` plus ties), with their shapes.
void mask_blobs(const Masks& masks, size_t index, const BlobLimits& limits, Scratch& scratch, std::vector<Found>& out) {
  const NamedMask& m = masks[index];
  if (m.mask.empty()) return;
  run_components(m.mask, limits.connectivity, scratch.components, &scratch.runs);
  group_runs(scratch);
  const auto other = [&](int x, int y) { return other_mask_at(masks, index, x, y); };
  std::vector<std::pair<Blob, size_t>> kept;  // blob (size and box), component
  for (size_t ci = 0; ci < scratch.components.size(); ++ci) {
    const RunComponent& c = scratch.components[ci];
    const auto area = static_cast<int>(c.n);
    if (area < limits.min_size || (limits.max_size > 0 && area > limits.max_size)) continue;
    const std::array<int, 4> box{c.x0, c.y0, c.x1 - c.x0, c.y1 - c.y0};
    const int e = limits.edge_margin;
    if (e > 0 && (c.x0 < e || c.y0 < e || c.x1 > m.mask.cols - e || c.y1 > m.mask.rows - e))
      continue;  // cut by the image border: not the object's shape
    if (limits.foot_rows > 0 || limits.side_cols > 0) {
      const auto runs = runs_of(scratch, ci);
      if (limits.foot_rows > 0 && foot_hidden(lowest_pixels(runs, box), box[0], limits.foot_rows, other))
        continue;  // behind something of another colour: its foot is hidden
      if (limits.side_cols > 0 && side_hidden(runs, {0, 0}, box, limits.side_cols, other))
        continue;  // beside and behind something nearer: its side is hidden
    }
    Blob b;
    b.bbox = box;
    b.size = area;
    kept.emplace_back(std::move(b), ci);
  }
  std::sort(kept.begin(), kept.end(),
            [](const auto& a, const auto& b) { return coarse_key(a.first) < coarse_key(b.first); });
  if (limits.max_blobs > 0 && kept.size() > static_cast<size_t>(limits.max_blobs)) {
    size_t end = static_cast<size_t>(limits.max_blobs);  // keep ties with the last one: no scan order leaks
    while (end < kept.size() && coarse_key(kept[end].first) == coarse_key(kept[end - 1].first)) ++end;
    kept.resize(end);
  }
  for (const auto& [coarse, ci] : kept) {
    const auto runs = runs_of(scratch, ci);
    Found f{blob_of(scratch.components[ci], runs, {0, 0}, m.name), index, {}};
    if (limits.cover_cols > 0) f.blob.side_cover = side_cover(runs, {0, 0}, f.blob.bbox, limits.cover_cols, other);
    if (to_cut(f.blob, limits)) {
      cv::Point origin;
      const cv::Mat region = region_mask(runs, f.blob.bbox, origin);
      Cut cut;
      cut_parts(region, region, origin, 0, masks, index, limits, cut);
      rejoin_caps(cut, region, origin, masks, index, limits);
      f.parts = sorted_parts(cut);
    }
    out.push_back(std::move(f));
  }
}

}  // namespace

Blobs extract_blobs(const Masks& masks, const BlobLimits& limits) {
  std::vector<Found> found;
  Scratch scratch;  // one set of buffers for every mask
  for (size_t i = 0; i < masks.size(); ++i) mask_blobs(masks, i, limits, scratch, found);
  std::sort(found.begin(), found.end(), [](const Found& f, const Found& g) {
    const Blob &p = f.blob, &q = g.blob;
    return std::tuple(coarse_key(p), f.mask, p.centroid[1], p.centroid[0]) <
           std::tuple(coarse_key(q), g.mask, q.centroid[1], q.centroid[0]);
  });
  if (limits.max_blobs > 0 && found.size() > static_cast<size_t>(limits.max_blobs))
    found.resize(static_cast<size_t>(limits.max_blobs));
  Blobs sorted;
  sorted.reserve(found.size());
  for (auto& f : found) sorted.push_back(std::move(f.blob));
  for (size_t i = 0; i < found.size(); ++i) {  // the parts after every whole blob, naming theirs
    const auto first = static_cast<int>(sorted.size());
    for (auto& part : found[i].parts) {
      part.part_of = static_cast<int>(i);
      if (part.rejoins) *part.rejoins += first;
      sorted.push_back(std::move(part));
    }
  }
  return sorted;
}

NodeSpec BlobExtract::spec() {
  return SpecBuilder(
             "blob.extract",
             "Connected regions of masks with size, bbox, centroid, eccentricity, theta, fill, solidity, notch.")
      .input(kMasks, "masks", InputMode::trigger, "named 0/255 masks")
      .output(kBlobs, "blobs", "blobs of every mask, largest first")
      .integer("min_size", 20, 1, {}, "smallest blob kept (pixels)", true)
      .integer("max_size", 0, 0, {}, "largest blob kept (pixels); 0 = no limit", true)
      .integer("max_blobs", 0, 0, {}, "keep the largest N blobs over all masks; 0 = all", true)
      .integer("foot_rows", 0, 0, {},
               "drop blobs with another mask's pixels in this many rows under a third of their columns and their "
               "foot showing nowhere beside them (a hidden foot); 0 = off",
               true)
      .integer(
          "edge_margin", 0, 0, {},
          "drop blobs whose bounding box comes within this many pixels of the image edge (cut objects); 0 = keep all",
          true)
      .integer("side_cols", 0, 0, {},
               "drop blobs with another mask within this many columns beside half of their rows on one side, "
               "and under their foot there (behind a nearer object); 0 = off",
               true)
      .integer("cover_cols", 4, 0, {},
               "columns beside a blob searched for a nearer object for its side_cover feature (the fraction of "
               "its rows on one side that the object hides); 0 = no side_cover",
               true)
      .number("split_solidity", 0, 0, 1,
              "also cut blobs with solidity below this at their notches (two overlapping objects of one colour); "
              "the parts follow the blobs with part_of; 0 = off",
              true)
      .number("split_notch", 0, 0, {},
              "also cut blobs whose notch (deepest notch / sqrt(size)) is at least this; 0 = off", true)
      .number("split_depth", 4, 1, {}, "shallowest notch a cut starts at (pixels)", true)
      .choice("connectivity", "8", {"4", "8"}, "pixel neighbourhood of a region")
      .path("robot", "", "robot description for realsize (graphs/robots/b21.json); \"\" = no realsize")
      .choice("camera", "left", {"left", "right"}, "camera of the robot the masks come from");
}

void BlobExtract::update(const Params& p) {
  limits_.min_size = p.get<int>("min_size");
  limits_.max_size = p.get<int>("max_size");
  limits_.max_blobs = p.get<int>("max_blobs");
  limits_.edge_margin = p.get<int>("edge_margin");
  limits_.foot_rows = p.get<int>("foot_rows");
  limits_.side_cols = p.get<int>("side_cols");
  limits_.cover_cols = p.get<int>("cover_cols");
  limits_.split_below = p.get<double>("split_solidity");
  limits_.split_notch = p.get<double>("split_notch");
  limits_.split_depth = p.get<double>("split_depth");
}

void BlobExtract::configure(const Params& p) {
  update(p);
  limits_.connectivity = p.get<std::string>("connectivity") == "4" ? 4 : 8;
  camera_ = p.get<std::string>("camera") == "right" ? 1 : 0;
  robot_.reset();
  if (auto path = p.get<std::string>("robot"); !path.empty()) {
    RobotDescription robot;
    if (Diagnostics errors = load_robot_description(path, robot); !errors.empty()) {
      std::string all = "blob.extract: cannot use the robot description";
      for (const auto& e : errors) all += "\n  " + format(e);
      throw ConfigError(all);
    }
    robot_ = std::move(robot);
  }
}

void BlobExtract::process(Context& ctx) {
  const Masks* masks = ctx.in(kMasks);
  if (!masks) return;
  Blobs blobs = extract_blobs(*masks, limits_);
  if (robot_) {
    // The masks' own capture pose (the wave's, in a graph; a harness may set it per packet).
    if (auto view = camera_view(*robot_, ctx.packet(kMasks.index).meta().pose, camera_)) {
      for (auto& b : blobs) {
        const double u = b.bbox[0] + (b.bbox[2] - 1) / 2.0, v = b.bbox[1] + b.bbox[3] - 1;
        if (auto floor = floor_point(*view, u, v))
          b.realsize = b.size * pixel_area_at(*view, optical_depth(*view, *floor));
      }
    }
  }
  ctx.out(kBlobs, std::move(blobs));
}

}  // namespace fovea::ops
