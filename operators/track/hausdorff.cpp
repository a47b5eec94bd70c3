#include "operators/track/hausdorff.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace fovea::ops {

namespace {

// The disk {(dx, dy) : dx² + dy² ≤ r²}. OpenCV's MORPH_ELLIPSE rounds the row half-widths and so
// holds points slightly farther than r (r = 5: (5, 1) at 5.10); dilating by it would not be the
// same test as the distance transform.
cv::Mat disk(double r) {
  const int R = static_cast<int>(std::floor(r + 1e-9));
  cv::Mat k = cv::Mat::zeros(2 * R + 1, 2 * R + 1, CV_8UC1);
  for (int dy = -R; dy <= R; ++dy)
    for (int dx = -R; dx <= R; ++dx)
      if (dx * dx + dy * dy <= r * r + 1e-9) k.at<uchar>(dy + R, dx + R) = 1;
  return k;
}

// Frame edges copied into a zero crop of `area` (which may reach outside the frame): 255 on edges.
cv::Mat edge_crop(const cv::Mat& edges, const cv::Rect& area) {
  cv::Mat crop = cv::Mat::zeros(area.size(), CV_8UC1);
  const cv::Rect inside = area & cv::Rect(0, 0, edges.cols, edges.rows);
  if (inside.area() > 0) cv::compare(edges(inside), 0, crop(inside - area.tl()), cv::CMP_NE);
  return crop;
}

cv::Rect bounds(const std::vector<cv::Point>& pts) {
  int x0 = pts.front().x, x1 = x0, y0 = pts.front().y, y1 = y0;
  for (const auto& p : pts) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

std::array<int, 4> box_of(const cv::Rect& r) { return {r.x, r.y, r.width, r.height}; }

// The squared distances dx² + dy² ≤ r² that lattice points can have, ascending, from 0.
std::vector<int> lattice_levels(double r) {
  const int R = static_cast<int>(std::floor(r + 1e-9));
  std::vector<int> levels;
  for (int dy = 0; dy <= R; ++dy)
    for (int dx = 0; dx <= R; ++dx)
      if (dx * dx + dy * dy <= r * r + 1e-9) levels.push_back(dx * dx + dy * dy);
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  return levels;
}

// At least n − allowed_misses of the model points (offsets from `base`) land on a set pixel;
// stops as soon as too many have missed (early rejection).
bool hits_enough(const uchar* base, const std::vector<ptrdiff_t>& offsets, size_t allowed_misses) {
  size_t misses = 0;
  for (const ptrdiff_t o : offsets)
    if (!base[o] && ++misses > allowed_misses) return false;
  return true;
}

}  // namespace

std::vector<cv::Point> thin_out(std::vector<cv::Point> pts, size_t max_points) {
  if (max_points == 0 || pts.size() <= max_points) return pts;
  std::vector<cv::Point> out;
  out.reserve(max_points);
  // Evenly spaced picks by index: for raster-ordered pixels that is an even spatial thinning.
  for (size_t i = 0; i < max_points; ++i) out.push_back(pts[i * pts.size() / max_points]);
  return out;
}

size_t hausdorff_rank(size_t n, double fraction) {
  const auto k = static_cast<size_t>(std::ceil(fraction * static_cast<double>(n) - 1e-9));
  return std::clamp<size_t>(k, 1, std::max<size_t>(n, 1));
}

std::vector<cv::Point> spiral_translations(cv::Point centre, int radius) {
  std::vector<cv::Point> t;
  t.reserve(static_cast<size_t>((2 * radius + 1) * (2 * radius + 1)));
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) t.emplace_back(dx, dy);
  std::stable_sort(t.begin(), t.end(), [](cv::Point a, cv::Point b) { return a.dot(a) < b.dot(b); });
  for (auto& p : t) p += centre;
  return t;
}

std::optional<HausdorffMatch> best_translation(const std::vector<cv::Point>& model, const cv::Mat& edges,
                                               const std::vector<cv::Point>& translations, double fraction,
                                               double max_distance) {
  if (model.empty() || translations.empty()) return std::nullopt;
  const size_t n = model.size();
  const size_t allowed_misses = n - hausdorff_rank(n, fraction);

  // One crop holds every translated model point plus the reach of the distance test.
  const cv::Rect mb = bounds(model), tb = bounds(translations);
  const int pad = static_cast<int>(std::ceil(max_distance)) + 1;
  const cv::Rect area(mb.x + tb.x - pad, mb.y + tb.y - pad, mb.width + tb.width - 1 + 2 * pad,
                      mb.height + tb.height - 1 + 2 * pad);
  const cv::Mat crop = edge_crop(edges, area);

  const auto step = static_cast<ptrdiff_t>(crop.step1());
  std::vector<ptrdiff_t> offsets(n);
  for (size_t i = 0; i < n; ++i) offsets[i] = (model[i].y - area.y) * step + (model[i].x - area.x);
  auto shift = [&](cv::Point g) { return static_cast<ptrdiff_t>(g.y) * step + g.x; };

  // "h_K(g) ≤ √s" ⇔ at least k translated points on the edges dilated by the disk of radius √s;
  // the candidates that pass, in search order, each rejected as soon as too many points missed.
  auto passing = [&](const std::vector<cv::Point>& from, int level) {
    cv::Mat dilated;
    cv::dilate(crop, dilated, disk(std::sqrt(static_cast<double>(level))));
    const uchar* hit = dilated.ptr<uchar>();
    std::vector<cv::Point> out;
    for (const cv::Point g : from)
      if (hits_enough(hit + shift(g), offsets, allowed_misses)) out.push_back(g);
    return out;
  };
  // On the pixel lattice h_K² is a sum of two squares: binary search over those levels ≤
  // max_distance² for the smallest at which some translation passes. Low levels reject fastest,
  // so the search starts in the middle over every translation, and the top level (the match
  // test itself) is only tried when nothing passed below it. The translations kept are those
  // passing at levels[hi]; the first of them is the one nearest the prediction.
  const std::vector<int> levels = lattice_levels(max_distance);
  std::vector<cv::Point> kept = translations;
  bool found = false;
  size_t lo = 0, hi = levels.size() - 1;
  while (lo < hi) {
    const size_t mid = (lo + hi) / 2;
    auto at_mid = passing(kept, levels[mid]);
    if (at_mid.empty()) {
      lo = mid + 1;
    } else {
      kept = std::move(at_mid);
      hi = mid;
      found = true;
    }
  }
  if (!found) {
    kept = passing(kept, levels[hi]);
    if (kept.empty()) return std::nullopt;
  }
  return HausdorffMatch{kept.front(), std::sqrt(static_cast<double>(levels[hi]))};
}

std::vector<cv::Point> edge_points_near(const std::vector<cv::Point>& model, const cv::Mat& edges, const cv::Mat* mask,
                                        double delta) {
  std::vector<cv::Point> out;
  if (model.empty()) return out;
  const int pad = static_cast<int>(std::ceil(delta)) + 1;
  const cv::Rect mb = bounds(model);
  const cv::Rect area = cv::Rect(mb.x - pad, mb.y - pad, mb.width + 2 * pad, mb.height + 2 * pad) &
                        cv::Rect(0, 0, edges.cols, edges.rows);
  if (area.area() == 0) return out;
  cv::Mat near_model = cv::Mat::zeros(area.size(), CV_8UC1);
  for (const auto& p : model)
    if (area.contains(p)) near_model.at<uchar>(p - area.tl()) = 255;
  cv::dilate(near_model, near_model, disk(delta));
  cv::Mat keep;
  cv::compare(edges(area), 0, keep, cv::CMP_NE);
  keep &= near_model;
  if (mask) {
    cv::Mat allowed;
    cv::compare((*mask)(area), 0, allowed, cv::CMP_NE);
    keep &= allowed;
  }
  cv::findNonZero(keep, out);
  for (auto& p : out) p += area.tl();
  return out;
}

NodeSpec TrackHausdorff::spec() {
  return SpecBuilder("track.hausdorff", "Tracks a contour model by the partial Hausdorff distance (paper §4.2).")
      .input(kEdges, "edges", InputMode::trigger, "mono8 edge image (edge.canny)")
      .input(kRegion, "region", InputMode::trigger, "(re)initialise the model inside the first blob's bbox", true)
      .input(kRoi, "roi", InputMode::trigger, "search only where the model centre lands in the first blob's bbox", true)
      .input(kMask, "mask", InputMode::trigger, "mono8: edges where it is 0 stay out of the model update", true)
      .output(kBlobs, "blobs", "the person: bbox and centroid of the matched model (empty: no match)")
      .output(kDistance, "distance", "{found, distance (h_K, px), translation, points}")
      .param(
          {"region", ParamType::any_json, json::array(), {}, {}, {}, "startup region [x, y, w, h] ([] = none)", false})
      .number("fraction", 0.8, 0.05, 1, "K: rank fraction of the partial Hausdorff distance")
      .number("max_distance", 4, 0.5, 30, "h_K above this (px) is no match", true)
      .number("delta", 2, 0, 30, "eq. 3: edge pixels within delta (px) of the matched model form the new model", true)
      .integer("search", 16, 1, 200, "translations tried: |dx|, |dy| <= search around the prediction", true)
      .flag("predict", false, "predict with the last translation (constant velocity)", true)
      .integer("min_points", 20, 1, 100000, "smallest model that initialises or replaces the last one", true)
      .integer("max_points", 800, 0, 1000000, "model points kept (evenly thinned; 0 = all): bounds the time", true)
      .integer("lost_after", 5, 1, 1000, "frames in a row without a match before person.lost", true)
      .integer("roi_search", 0, 0, 200, "> 0: search ±this around the roi box's centre (0: the whole roi box)", true)
      .choice("box", "model", {"model", "region"},
              "the blob: the matched model's bounding box, or the startup region moved along with it")
      .event("person.lost", {"frames", "x", "y"}, "no match for more than lost_after frames in a row")
      .event("person.found", {"distance", "x", "y"}, "first match after person.lost");
}

void TrackHausdorff::read_dynamic(const Params& p) {
  max_distance_ = p.get<double>("max_distance");
  delta_ = p.get<double>("delta");
  search_ = p.get<int>("search");
  predict_ = p.get<bool>("predict");
  min_points_ = p.get<int>("min_points");
  max_points_ = p.get<int>("max_points");
  lost_after_ = p.get<int>("lost_after");
  roi_search_ = p.get<int>("roi_search");
}

void TrackHausdorff::configure(const Params& p) {
  const json& r = p.at("region");
  if (!r.is_array() || (!r.empty() && r.size() != 4))
    throw ConfigError("track.hausdorff: region must be [] or [x, y, w, h], got " + r.dump());
  start_region_.reset();
  if (!r.empty()) {
    std::array<int, 4> box{};
    for (size_t i = 0; i < 4; ++i) {
      if (!r[i].is_number()) throw ConfigError("track.hausdorff: region[" + std::to_string(i) + "] is not a number");
      box[i] = static_cast<int>(std::lround(r[i].get<double>()));
    }
    if (box[2] <= 0 || box[3] <= 0) throw ConfigError("track.hausdorff: region width and height must be > 0");
    start_region_ = box;
  }
  fraction_ = p.get<double>("fraction");
  report_region_ = p.get<std::string>("box") == "region";
  read_dynamic(p);
  model_.clear();
  velocity_ = {0, 0};
  misses_ = 0;
  lost_ = false;
}

void TrackHausdorff::update(const Params& p) { read_dynamic(p); }

bool TrackHausdorff::initialise(const cv::Mat& edges, const cv::Mat* mask, const std::array<int, 4>& box) {
  const cv::Rect r = cv::Rect(box[0], box[1], box[2], box[3]) & cv::Rect(0, 0, edges.cols, edges.rows);
  std::vector<cv::Point> pts;
  if (r.area() > 0 && mask) cv::findNonZero(edges(r) & (*mask)(r), pts);  // only where the person may be
  else if (r.area() > 0) cv::findNonZero(edges(r), pts);
  if (pts.size() < static_cast<size_t>(min_points_)) return false;
  for (auto& p : pts) p += r.tl();
  model_ = thin_out(std::move(pts), static_cast<size_t>(max_points_));
  box_ = cv::Rect(box[0], box[1], box[2], box[3]);
  velocity_ = {0, 0};
  misses_ = 0;
  lost_ = false;
  return true;
}

std::vector<cv::Point> TrackHausdorff::candidates(const Blobs* roi) const {
  // With predict the person keeps moving while unmatched (occluded): the model stays where it
  // was last matched, so the prediction is the last translation times the frames since.
  const cv::Point pred = predict_ ? velocity_ * (misses_ + 1) : cv::Point(0, 0);
  if (!roi || roi->empty()) return spiral_translations(pred, search_);
  // Model centre inside the roi box (or near its centre), nearest to the prediction first.
  const cv::Rect mb = report_region_ && roi_search_ > 0 ? box_ : bounds(model_);
  const cv::Point c(mb.x + mb.width / 2, mb.y + mb.height / 2);
  const auto& b = roi->front().bbox;
  std::vector<cv::Point> t;
  if (roi_search_ > 0) t = spiral_translations(cv::Point(b[0] + b[2] / 2 - c.x, b[1] + b[3] / 2 - c.y), roi_search_);
  for (int y = b[1]; roi_search_ == 0 && y < b[1] + b[3]; ++y)
    for (int x = b[0]; x < b[0] + b[2]; ++x) t.emplace_back(x - c.x, y - c.y);
  std::stable_sort(t.begin(), t.end(),
                   [&](cv::Point a, cv::Point b2) { return (a - pred).dot(a - pred) < (b2 - pred).dot(b2 - pred); });
  return t;
}

void TrackHausdorff::report(Context& ctx, const std::optional<HausdorffMatch>& m) {
  Blobs blobs;
  json d = {{"found", m.has_value()}, {"distance", nullptr}, {"translation", {0, 0}}, {"points", model_.size()}};
  if (m) {
    d["distance"] = m->distance;
    d["translation"] = {m->translation.x, m->translation.y};
  }
  if (m && !model_.empty()) {
    Blob b;
    const cv::Rect r = report_region_ ? box_ : bounds(model_);
    b.bbox = box_of(r);
    double sx = 0, sy = 0;
    for (const auto& p : model_) sx += p.x, sy += p.y;
    b.centroid = {sx / static_cast<double>(model_.size()), sy / static_cast<double>(model_.size())};
    if (report_region_) b.centroid = {r.x + (r.width - 1) / 2.0, r.y + (r.height - 1) / 2.0};
    b.size = static_cast<double>(model_.size());
    b.fill = static_cast<double>(r.area()) / b.size;
    blobs.push_back(std::move(b));
  }
  ctx.out(kBlobs, std::move(blobs));
  ctx.out(kDistance, JsonValue{std::move(d)});
}

void TrackHausdorff::process(Context& ctx) {
  const cv::Mat* edges = ctx.in(kEdges);
  if (!edges) return;
  if (edges->type() != CV_8UC1)
    throw std::runtime_error("track.hausdorff expects a mono8 edge image, got type " + std::to_string(edges->type()));
  const cv::Mat* mask = ctx.in(kMask);
  if (mask && (mask->type() != CV_8UC1 || mask->size() != edges->size()))
    throw std::runtime_error("track.hausdorff: mask must be mono8 and the size of the edge image");

  const Blobs* region = ctx.in(kRegion);
  std::optional<std::array<int, 4>> init;
  if (region && !region->empty()) init = region->front().bbox;
  else if (model_.empty() && start_region_) init = start_region_;
  if (init) {
    // The startup frame: the model is what is there; report it as a perfect match.
    const bool ok = initialise(*edges, mask, *init);
    report(ctx, ok ? std::optional<HausdorffMatch>(HausdorffMatch{{0, 0}, 0}) : std::nullopt);
    return;
  }
  if (model_.empty()) {
    report(ctx, std::nullopt);
    return;
  }

  const auto m = best_translation(model_, *edges, candidates(ctx.in(kRoi)), fraction_, max_distance_);
  if (m) {
    std::vector<cv::Point> matched = model_;
    for (auto& p : matched) p += m->translation;
    auto next = edge_points_near(matched, *edges, mask, delta_);
    // The blob is where the matched model is; the model follows shape changes (eq. 3).
    model_ = std::move(matched);
    box_ += m->translation;
    velocity_ = cv::Point(m->translation.x / (misses_ + 1), m->translation.y / (misses_ + 1));  // per frame
    if (lost_) {
      const cv::Rect r = bounds(model_);
      ctx.emit("person.found", {{"distance", m->distance}, {"x", r.x + r.width / 2}, {"y", r.y + r.height / 2}});
    }
    misses_ = 0;
    lost_ = false;
    report(ctx, m);
    if (next.size() >= static_cast<size_t>(min_points_))
      model_ = thin_out(std::move(next), static_cast<size_t>(max_points_));
    return;
  }
  ++misses_;
  if (misses_ > lost_after_ && !lost_) {
    lost_ = true;
    const cv::Rect r = bounds(model_);
    ctx.emit("person.lost", {{"frames", misses_}, {"x", r.x + r.width / 2}, {"y", r.y + r.height / 2}});
  }
  report(ctx, std::nullopt);
}

}  // namespace fovea::ops
