#include "operators/color/histogram_model.hpp"

#include <opencv2/imgproc.hpp>

#include "operators/color/chromaticity.hpp"

namespace fovea::ops {

NodeSpec HistogramModel::spec() {
  SpecBuilder b("color.histogram_model", "2-D r–g colour histogram of a person from a startup region.");
  b.input(kImage, "image", InputMode::trigger, "BGR8 frame")
      .input(kRegion, "region", InputMode::latest, "new startup region [x, y, w, h]: rebuild from this frame", true)
      .output(kModel, "model", "float32 bins × bins histogram (row r, column g), fullest bin = 1");
  StartupRegion::declare(b);
  b.integer("bins", 32, 4, 256, "bins per chromaticity axis")
      .integer("min_intensity", 10, 0, 255, "darker pixels (mean of R, G, B) are not counted")
      .event("model.built", {"kind", "region", "bins", "pixels", "peak"}, "a model was built from the startup region");
  return b;
}

void HistogramModel::configure(const Params& p) {
  bins_ = p.get<int>("bins");
  min_intensity_ = p.get<int>("min_intensity");
  startup_.configure(p);
  model_ = cv::Mat();
}

void HistogramModel::update(const Params& p) { startup_.update(p); }

void HistogramModel::process(Context& ctx) {
  const cv::Mat* in = ctx.in(kImage);
  if (!in) return;
  if (in->type() != CV_8UC3)
    throw std::runtime_error("color.histogram_model expects a BGR8 image, got type " + std::to_string(in->type()));
  if (auto region = startup_.due(ctx.packet(kRegion.index), in->size())) {
    cv::Mat rg, valid;
    rg_chromaticity((*in)(*region), min_intensity_, rg, valid);
    const int pixels = cv::countNonZero(valid);
    if (pixels == 0)
      throw std::runtime_error("color.histogram_model: no pixel of the startup region is brighter than min_intensity " +
                               std::to_string(min_intensity_));
    RgHistogramAxes axes;
    const int sizes[2] = {bins_, bins_};
    cv::Mat hist;
    cv::calcHist(&rg, 1, axes.channels, valid, hist, 2, sizes, axes.ranges);
    double peak = 0;
    cv::Point at;
    cv::minMaxLoc(hist, nullptr, &peak, nullptr, &at);
    cv::Mat scaled;  // a new buffer: `model_ = hist / peak` would write into the one sent before
    hist.convertTo(scaled, CV_32F, 1.0 / peak);
    model_ = scaled;
    const auto centre = [&](int i) { return (i + 0.5) / bins_; };
    ctx.emit("model.built", {{"kind", "rg_histogram"},
                             {"region", {region->x, region->y, region->width, region->height}},
                             {"bins", bins_},
                             {"pixels", pixels},
                             {"peak", {centre(at.y), centre(at.x)}}});
  }
  if (!model_.empty()) ctx.out(kModel, model_);
}

}  // namespace fovea::ops
