#include "operators/blob/extract.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "operators/blob/run_components.hpp"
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

// The convex hull's area of a component's pixels taken as unit squares: the hull of the outer
// corners of each row's leftmost and rightmost pixel (its runs come row by row).
double hull_area(const std::vector<const ComponentRun*>& runs) {
  std::vector<cv::Point> corners;
  corners.reserve(4 * runs.size());
  for (size_t k = 0; k < runs.size();) {
    const int y = runs[k]->y, left = runs[k]->s;
    int right = runs[k]->e;
    for (; k < runs.size() && runs[k]->y == y; ++k) right = std::max(right, runs[k]->e);
    corners.insert(corners.end(), {{left, y}, {right, y}, {left, y + 1}, {right, y + 1}});
  }
  std::vector<cv::Point> hull;
  cv::convexHull(corners, hull);
  return cv::contourArea(hull);
}

// Per column of the box [x, y, w, h], the component's lowest pixel there (−1: none).
std::vector<int> lowest_pixels(const std::vector<const ComponentRun*>& runs, const std::array<int, 4>& box) {
  std::vector<int> bottom(static_cast<size_t>(box[2]), -1);
  for (const ComponentRun* r : runs)  // rows come in order: the last run over a column is its lowest
    for (int x = r->s; x < r->e; ++x) bottom[static_cast<size_t>(x - box[0])] = r->y;
  return bottom;
}

// Whether another mask touches the blob's foot: in how many of its columns a pixel of another
// mask lies within `rows` rows under the blob's lowest pixel of that column. Something of another
// colour stands in front of the foot when that holds for a third of the blob's width.
constexpr int kFootCover = 3;
bool foot_hidden(const Masks& masks, size_t own, const std::vector<int>& bottom, int x0, int rows) {
  int hit = 0;
  for (size_t c = 0; c < bottom.size(); ++c) {
    const int x = x0 + static_cast<int>(c);
    if (bottom[c] < 0) continue;
    bool covered = false;
    for (size_t i = 0; i < masks.size() && !covered; ++i) {
      const cv::Mat& o = masks[i].mask;
      if (i == own || o.empty() || x >= o.cols) continue;  // masks of another size: only where they overlap
      for (int y = bottom[c] + 1; y <= std::min(bottom[c] + rows, o.rows - 1) && !covered; ++y)
        covered = o.at<uchar>(y, x) != 0;
    }
    hit += covered;
  }
  return hit > 0 && kFootCover * hit >= static_cast<int>(bottom.size());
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

// The blobs of one mask that pass the filters (at most `max_blobs` plus ties), with their shapes.
void mask_blobs(const Masks& masks, size_t index, const BlobLimits& limits, Scratch& scratch, Blobs& out) {
  const NamedMask& m = masks[index];
  if (m.mask.empty()) return;
  run_components(m.mask, limits.connectivity, scratch.components, &scratch.runs);
  group_runs(scratch);
  std::vector<std::pair<Blob, size_t>> kept;  // blob, component
  for (size_t ci = 0; ci < scratch.components.size(); ++ci) {
    const RunComponent& c = scratch.components[ci];
    const auto area = static_cast<int>(c.n);
    if (area < limits.min_size || (limits.max_size > 0 && area > limits.max_size)) continue;
    const std::array<int, 4> box{c.x0, c.y0, c.x1 - c.x0, c.y1 - c.y0};
    const int e = limits.edge_margin;
    if (e > 0 && (c.x0 < e || c.y0 < e || c.x1 > m.mask.cols - e || c.y1 > m.mask.rows - e))
      continue;  // cut by the image border: not the object's shape
    if (limits.foot_rows > 0 &&
        foot_hidden(masks, index, lowest_pixels(runs_of(scratch, ci), box), box[0], limits.foot_rows))
      continue;  // behind something of another colour: its foot is hidden
    Blob b;
    b.bbox = box;
    b.size = area;
    b.color = m.name;
    kept.emplace_back(std::move(b), ci);
  }
  std::sort(kept.begin(), kept.end(),
            [](const auto& a, const auto& b) { return coarse_key(a.first) < coarse_key(b.first); });
  if (limits.max_blobs > 0 && kept.size() > static_cast<size_t>(limits.max_blobs)) {
    size_t end = static_cast<size_t>(limits.max_blobs);  // keep ties with the last one: no scan order leaks
    while (end < kept.size() && coarse_key(kept[end].first) == coarse_key(kept[end - 1].first)) ++end;
    kept.resize(end);
  }
  for (auto& [blob, ci] : kept) {
    set_shape(blob, scratch.components[ci]);
    blob.solidity = blob.size / hull_area(runs_of(scratch, ci));
    out.push_back(std::move(blob));
  }
}

}  // namespace

Blobs extract_blobs(const Masks& masks, const BlobLimits& limits) {
  Blobs out;
  std::vector<size_t> mask_of;
  Scratch scratch;  // one set of buffers for every mask
  for (size_t i = 0; i < masks.size(); ++i) {
    mask_blobs(masks, i, limits, scratch, out);
    mask_of.resize(out.size(), i);
  }
  std::vector<size_t> order(out.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const Blob &p = out[a], &q = out[b];
    return std::tuple(coarse_key(p), mask_of[a], p.centroid[1], p.centroid[0]) <
           std::tuple(coarse_key(q), mask_of[b], q.centroid[1], q.centroid[0]);
  });
  if (limits.max_blobs > 0 && order.size() > static_cast<size_t>(limits.max_blobs))
    order.resize(static_cast<size_t>(limits.max_blobs));
  Blobs sorted;
  sorted.reserve(order.size());
  for (size_t i : order) sorted.push_back(std::move(out[i]));
  return sorted;
}

NodeSpec BlobExtract::spec() {
  return SpecBuilder("blob.extract",
                     "Connected regions of masks with size, bbox, centroid, eccentricity, theta, fill, solidity.")
      .input(kMasks, "masks", InputMode::trigger, "named 0/255 masks")
      .output(kBlobs, "blobs", "blobs of every mask, largest first")
      .integer("min_size", 20, 1, {}, "smallest blob kept (pixels)", true)
      .integer("max_size", 0, 0, {}, "largest blob kept (pixels); 0 = no limit", true)
      .integer("max_blobs", 0, 0, {}, "keep the largest N blobs over all masks; 0 = all", true)
      .integer("foot_rows", 0, 0, {},
               "drop blobs with another mask's pixels in this many rows under a third of their columns (a hidden "
               "foot); 0 = off",
               true)
      .integer(
          "edge_margin", 0, 0, {},
          "drop blobs whose bounding box comes within this many pixels of the image edge (cut objects); 0 = keep all",
          true)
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
