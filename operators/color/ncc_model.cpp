#include "operators/color/ncc_model.hpp"

#include <cmath>

#include "operators/color/person_models.hpp"

namespace fovea::ops {

void ncc_box_mask(const cv::Mat& bgr, const NccBox& box, cv::Mat& mask) {
  mask.create(bgr.size(), CV_8UC1);
  const int scale = NccBox::kScale;
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* p = bgr.ptr<uchar>(y);
    uchar* out = mask.ptr<uchar>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const int b = p[3 * x], g = p[3 * x + 1], r = p[3 * x + 2];
      const int s = b + g + r;
      const int rs = r * scale, gs = g * scale;
      // Bitwise & of comparisons keeps the loop free of branches (vectorisable).
      const int inside = (s >= box.s_lo) & (s <= box.s_hi) & (rs >= box.r_lo * s) & (rs <= box.r_hi * s) &
                         (gs >= box.g_lo * s) & (gs <= box.g_hi * s);
      out[x] = static_cast<uchar>(-inside);
    }
  }
}

NodeSpec NccModel::spec() {
  SpecBuilder b("color.ncc_model", "Modified NCC colour model of a person from a startup region, and its binary image.");
  b.input(kImage, "image", InputMode::trigger, "BGR8 frame")
      .input(kRegion, "region", InputMode::latest, "new startup region [x, y, w, h]: rebuild from this frame", true)
      .output(kMasks, "masks", "one mask named `name`: pixels inside the model's NCC rectangle")
      .output(kModel, "model", "the model, on frames that build it");
  StartupRegion::declare(b);
  b.number("k", 1, 0.1, 10, "bounds are mean ∓ k·σ (the paper: 1)", true)
      .integer("min_intensity", 10, 0, 255, "darker pixels (mean of R, G, B) are never inside")
      .choice("intensity", "off", {"off", "model"}, "model: also bound the intensity to μ_I ∓ intensity_k·σ_I")
      .number("intensity_k", 2, 0.1, 10, "width of the intensity band in σ_I", true)
      .text("name", "person", "name of the output mask")
      .number("after", 0, 0, 600, "s after the first frame before the first model is built (time to step into the region)")
      .text("store", "", "keep each model in the person models under this id (\"new\": a fresh person-N)")
      .text("person", "", "start with the stored model of this person id instead of building one")
      .event("model.built", {"kind", "region", "r", "g", "pixels", "id"},
             "a model was built from the startup region (id: where it is stored)");
  return b;
}

void NccModel::read(const Params& p) {
  k_ = p.get<double>("k");
  intensity_k_ = p.get<double>("intensity_k");
  min_intensity_ = p.get<int>("min_intensity");
  use_intensity_ = p.get<std::string>("intensity") == "model";
  name_ = p.get<std::string>("name");
}

void NccModel::configure(const Params& p) {
  read(p);
  startup_.configure(p);
  built_ = false;
  first_stamp_.reset();
  after_ = p.get<double>("after");
  store_ = p.get<std::string>("store");
  const auto person = p.get<std::string>("person");
  if (person.empty()) return;
  std::optional<json> stored = PersonModels::get(person);
  if (!stored || !stored->contains("stats") || stored->at("stats").size() != stats_.size())
    throw ConfigError("person: no colour model of person \"" + person + "\" is stored (startup-person builds one)");
  for (size_t i = 0; i < stats_.size(); ++i) stats_[i] = stored->at("stats")[i].get<double>();
  built_ = true;
  startup_.skip();
  set_box();
}

void NccModel::update(const Params& p) {
  read(p);
  startup_.update(p);
  if (built_) set_box();
}

void NccModel::set_box() {
  const auto [mr, sr, mg, sg, mi, si] = stats_;
  const double s = NccBox::kScale;
  // Rounded outwards, so a shirt of one exact colour (σ = 0) stays inside its own model.
  box_.r_lo = static_cast<int>(std::floor(std::max(0.0, mr - k_ * sr) * s));
  box_.r_hi = static_cast<int>(std::ceil(std::min(1.0, mr + k_ * sr) * s));
  box_.g_lo = static_cast<int>(std::floor(std::max(0.0, mg - k_ * sg) * s));
  box_.g_hi = static_cast<int>(std::ceil(std::min(1.0, mg + k_ * sg) * s));
  box_.s_lo = std::max(1, 3 * min_intensity_);
  box_.s_hi = 765;
  if (use_intensity_) {
    box_.s_lo = std::max(box_.s_lo, static_cast<int>(std::floor(3 * (mi - intensity_k_ * si))));
    box_.s_hi = std::min(765, static_cast<int>(std::ceil(3 * (mi + intensity_k_ * si))));
  }
}

json NccModel::build(const cv::Mat& bgr, const cv::Rect& region) {
  double n = 0, sum[3] = {0, 0, 0}, sq[3] = {0, 0, 0};
  const int s_min = std::max(1, 3 * min_intensity_);
  for (int y = region.y; y < region.y + region.height; ++y) {
    const uchar* p = bgr.ptr<uchar>(y);
    for (int x = region.x; x < region.x + region.width; ++x) {
      const double b = p[3 * x], g = p[3 * x + 1], r = p[3 * x + 2], s = b + g + r;
      if (s < s_min) continue;
      const double v[3] = {r / s, g / s, s / 3};
      for (int i = 0; i < 3; ++i) {
        sum[i] += v[i];
        sq[i] += v[i] * v[i];
      }
      ++n;
    }
  }
  if (n == 0)
    throw std::runtime_error("color.ncc_model: no pixel of the startup region is brighter than min_intensity " +
                             std::to_string(min_intensity_));
  for (int i = 0; i < 3; ++i) {
    const double mean = sum[i] / n;
    stats_[2 * static_cast<size_t>(i)] = mean;
    stats_[2 * static_cast<size_t>(i) + 1] = std::sqrt(std::max(0.0, sq[i] / n - mean * mean));
  }
  built_ = true;
  set_box();
  const double s = NccBox::kScale;
  json model = {{"kind", "ncc"},
                {"r", {box_.r_lo / s, box_.r_hi / s}},
                {"g", {box_.g_lo / s, box_.g_hi / s}},
                {"mean", {stats_[0], stats_[2]}},
                {"sigma", {stats_[1], stats_[3]}},
                {"k", k_},
                {"region", {region.x, region.y, region.width, region.height}},
                {"pixels", static_cast<int64_t>(n)}};
  if (use_intensity_) model["intensity"] = {box_.s_lo / 3.0, box_.s_hi / 3.0};
  return model;
}

void NccModel::process(Context& ctx) {
  const cv::Mat* in = ctx.in(kImage);
  if (!in) return;
  if (in->type() != CV_8UC3)
    throw std::runtime_error("color.ncc_model expects a BGR8 image, got type " + std::to_string(in->type()));
  if (!first_stamp_) first_stamp_ = ctx.wave().stamp;
  const bool waiting = !built_ && ctx.wave().stamp < *first_stamp_ + after_;
  std::optional<cv::Rect> region;
  if (!waiting) region = startup_.due(ctx.packet(kRegion.index), in->size());
  if (region) {
    json model = build(*in, *region);
    json event = {{"kind", "ncc"}, {"region", model["region"]}, {"r", model["r"]}, {"g", model["g"]},
                  {"pixels", model["pixels"]}};
    if (!store_.empty()) {
      json kept = model;
      kept["stats"] = stats_;
      model["id"] = event["id"] = PersonModels::put(store_, std::move(kept));
    }
    ctx.emit("model.built", std::move(event));
    ctx.out(kModel, JsonValue{std::move(model)});
  }
  if (!built_) return;
  cv::Mat mask;
  ncc_box_mask(*in, box_, mask);
  ctx.out(kMasks, Masks{{name_, std::move(mask)}});
}

}  // namespace fovea::ops
