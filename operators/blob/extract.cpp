#include "operators/blob/extract.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "robot/camera_geometry.hpp"

namespace fovea::ops {

namespace {

// The stable order of the header, without the centroid (known only after the moment pass).
auto coarse_key(const Blob& b) { return std::make_tuple(-b.size, b.bbox[1], b.bbox[0], b.bbox[2], b.bbox[3]); }

struct Moments {
  int64_t sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
};

void set_shape(Blob& b, const Moments& m) {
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

// The blobs of one mask that pass the size filters (at most `max_blobs` plus ties).
// Whether another mask touches the blob's foot: in how many of its columns a pixel of another
// mask lies within `rows` rows under the blob's lowest pixel of that column. Something of another
// colour stands in front of the foot when that holds for kFootCover of the blob's width.
constexpr int kFootCover = 3;  // 1/3
bool foot_hidden(const Masks& masks, size_t own, const cv::Mat& labels, int label, const std::array<int, 4>& box,
                 int rows) {
  const int x0 = box[0], x1 = box[0] + box[2], y0 = box[1], y1 = box[1] + box[3];
  int hit = 0;
  for (int x = x0; x < x1; ++x) {
    int bottom = y1 - 1;
    while (bottom >= y0 && labels.at<int>(bottom, x) != label) --bottom;
    if (bottom < y0) continue;
    bool covered = false;
    for (size_t i = 0; i < masks.size() && !covered; ++i) {
      const cv::Mat& o = masks[i].mask;
      if (i == own || o.empty() || x >= o.cols) continue;  // masks of another size: only where they overlap
      for (int y = bottom + 1; y <= std::min(bottom + rows, o.rows - 1) && !covered; ++y)
        covered = o.at<uchar>(y, x) != 0;
    }
    hit += covered;
  }
  return hit > 0 && kFootCover * hit >= box[2];
}

void mask_blobs(const Masks& masks, size_t index, const BlobLimits& limits, Blobs& out) {
  const NamedMask& m = masks[index];
  if (m.mask.empty()) return;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(m.mask, labels, stats, centroids, limits.connectivity, CV_32S);
  std::vector<std::pair<Blob, int>> kept;  // blob, label
  for (int l = 1; l < n; ++l) {
    const int* s = stats.ptr<int>(l);
    const int area = s[cv::CC_STAT_AREA];
    if (area < limits.min_size || (limits.max_size > 0 && area > limits.max_size)) continue;
    const int e = limits.edge_margin;
    if (e > 0 && (s[cv::CC_STAT_LEFT] < e || s[cv::CC_STAT_TOP] < e ||
                  s[cv::CC_STAT_LEFT] + s[cv::CC_STAT_WIDTH] > m.mask.cols - e ||
                  s[cv::CC_STAT_TOP] + s[cv::CC_STAT_HEIGHT] > m.mask.rows - e))
      continue;  // cut by the image border: not the object's shape
    if (limits.foot_rows > 0 &&
        foot_hidden(masks, index, labels, l,
                    {s[cv::CC_STAT_LEFT], s[cv::CC_STAT_TOP], s[cv::CC_STAT_WIDTH], s[cv::CC_STAT_HEIGHT]},
                    limits.foot_rows))
      continue;  // behind something of another colour: its foot is hidden
    Blob b;
    b.bbox = {s[cv::CC_STAT_LEFT], s[cv::CC_STAT_TOP], s[cv::CC_STAT_WIDTH], s[cv::CC_STAT_HEIGHT]};
    b.size = area;
    b.color = m.name;
    kept.emplace_back(std::move(b), l);
  }
  std::sort(kept.begin(), kept.end(),
            [](const auto& a, const auto& b) { return coarse_key(a.first) < coarse_key(b.first); });
  if (limits.max_blobs > 0 && kept.size() > static_cast<size_t>(limits.max_blobs)) {
    size_t end = static_cast<size_t>(limits.max_blobs);  // keep ties with the last one: no label order leaks
    while (end < kept.size() && coarse_key(kept[end].first) == coarse_key(kept[end - 1].first)) ++end;
    kept.resize(end);
  }
  if (kept.empty()) return;
  // One pass over the box the kept blobs span, moments per kept label.
  std::vector<int> slot(static_cast<size_t>(n), -1);
  int x0 = labels.cols, x1 = 0, y0 = labels.rows, y1 = 0;
  for (size_t i = 0; i < kept.size(); ++i) {
    const auto& box = kept[i].first.bbox;
    slot[static_cast<size_t>(kept[i].second)] = static_cast<int>(i);
    x0 = std::min(x0, box[0]), x1 = std::max(x1, box[0] + box[2]);
    y0 = std::min(y0, box[1]), y1 = std::max(y1, box[1] + box[3]);
  }
  std::vector<Moments> acc(kept.size());
  for (int y = y0; y < y1; ++y) {
    const int* row = labels.ptr<int>(y);
    for (int x = x0; x < x1; ++x) {
      if (row[x] == 0) continue;
      const int s = slot[static_cast<size_t>(row[x])];
      if (s < 0) continue;
      Moments& a = acc[static_cast<size_t>(s)];
      a.sx += x, a.sy += y, a.sxx += int64_t{x} * x, a.sxy += int64_t{x} * y, a.syy += int64_t{y} * y;
    }
  }
  for (size_t i = 0; i < kept.size(); ++i) {
    set_shape(kept[i].first, acc[i]);
    out.push_back(std::move(kept[i].first));
  }
}

}  // namespace

Blobs extract_blobs(const Masks& masks, const BlobLimits& limits) {
  Blobs out;
  std::vector<size_t> mask_of;
  for (size_t i = 0; i < masks.size(); ++i) {
    mask_blobs(masks, i, limits, out);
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
