#include "operators/blob/extract.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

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

// Whether another mask covers the rows under the box [x, y, w, h] across a tenth of its width:
// something of another colour stands in front of the object's foot.
bool foot_hidden(const Masks& masks, size_t own, const std::array<int, 4>& box, int rows) {
  const int x0 = box[0], x1 = box[0] + box[2], y0 = box[1] + box[3];
  int hit = 0;
  for (int x = x0; x < x1; ++x) {
    bool covered = false;
    for (size_t i = 0; i < masks.size() && !covered; ++i) {
      const cv::Mat& o = masks[i].mask;
      if (i == own || o.empty() || x >= o.cols) continue;  // masks of another size: only where they overlap
      for (int y = y0; y < std::min(y0 + rows, o.rows) && !covered; ++y) covered = o.at<uchar>(y, x) != 0;
    }
    hit += covered;
  }
  return hit > 0 && 10 * hit >= box[2];
}

// The blobs of one mask that pass the filters (at most `max_blobs` plus ties), with their shapes.
void mask_blobs(const Masks& masks, size_t index, const BlobLimits& limits, std::vector<RunComponent>& components,
                Blobs& out) {
  const NamedMask& m = masks[index];
  if (m.mask.empty()) return;
  run_components(m.mask, limits.connectivity, components);
  std::vector<std::pair<Blob, const RunComponent*>> kept;
  for (const RunComponent& c : components) {
    const auto area = static_cast<int>(c.n);
    if (area < limits.min_size || (limits.max_size > 0 && area > limits.max_size)) continue;
    const std::array<int, 4> box{c.x0, c.y0, c.x1 - c.x0, c.y1 - c.y0};
    const int e = limits.edge_margin;
    if (e > 0 && (c.x0 < e || c.y0 < e || c.x1 > m.mask.cols - e || c.y1 > m.mask.rows - e))
      continue;  // cut by the image border: not the object's shape
    if (limits.foot_rows > 0 && foot_hidden(masks, index, box, limits.foot_rows))
      continue;  // behind something of another colour: its foot is hidden
    Blob b;
    b.bbox = box;
    b.size = area;
    b.color = m.name;
    kept.emplace_back(std::move(b), &c);
  }
  std::sort(kept.begin(), kept.end(),
            [](const auto& a, const auto& b) { return coarse_key(a.first) < coarse_key(b.first); });
  if (limits.max_blobs > 0 && kept.size() > static_cast<size_t>(limits.max_blobs)) {
    size_t end = static_cast<size_t>(limits.max_blobs);  // keep ties with the last one: no scan order leaks
    while (end < kept.size() && coarse_key(kept[end].first) == coarse_key(kept[end - 1].first)) ++end;
    kept.resize(end);
  }
  for (auto& [blob, c] : kept) {
    set_shape(blob, *c);
    out.push_back(std::move(blob));
  }
}

}  // namespace

Blobs extract_blobs(const Masks& masks, const BlobLimits& limits) {
  Blobs out;
  std::vector<size_t> mask_of;
  std::vector<RunComponent> components;  // one buffer for every mask
  for (size_t i = 0; i < masks.size(); ++i) {
    mask_blobs(masks, i, limits, components, out);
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
  return SpecBuilder("blob.extract", "Connected regions of masks with size, bbox, centroid, eccentricity, theta, fill.")
      .input(kMasks, "masks", InputMode::trigger, "named 0/255 masks")
      .output(kBlobs, "blobs", "blobs of every mask, largest first")
      .integer("min_size", 20, 1, {}, "smallest blob kept (pixels)", true)
      .integer("max_size", 0, 0, {}, "largest blob kept (pixels); 0 = no limit", true)
      .integer("max_blobs", 0, 0, {}, "keep the largest N blobs over all masks; 0 = all", true)
      .integer("foot_rows", 0, 0, {},
               "drop blobs with another mask's pixels in this many rows under them (a hidden foot); 0 = off", true)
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
