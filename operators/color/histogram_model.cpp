#include "operators/color/histogram_model.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "operators/color/chromaticity.hpp"

namespace fovea::ops {

cv::Mat rgi_bin_index(const cv::Mat& bgr, int bins, int intensity_bins, int min_intensity) {
  CV_Assert(bgr.type() == CV_8UC3);
  cv::Mat index(bgr.size(), CV_32SC1);
  const int dark = std::max(1, 3 * min_intensity);
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* p = bgr.ptr<uchar>(y);
    int* out = index.ptr<int>(y);
    for (int x = 0; x < bgr.cols; ++x, p += 3) {
      const int s = p[0] + p[1] + p[2];
      if (s < dark) {
        out[x] = -1;
        continue;
      }
      const int r = std::min(p[2] * bins / s, bins - 1), g = std::min(p[1] * bins / s, bins - 1);
      const int i = std::min(s * intensity_bins / 768, intensity_bins - 1);
      out[x] = (i * bins + r) * bins + g;
    }
  }
  return index;
}

NodeSpec HistogramModel::spec() {
  SpecBuilder b("color.histogram_model", "2-D r–g colour histogram of a person from a startup region.");
  b.input(kImage, "image", InputMode::trigger, "BGR8 frame")
      .input(kRegion, "region", InputMode::latest, "new startup region [x, y, w, h]: rebuild from this frame", true)
      .output(kModel, "model", "float32 bins × bins histogram (row r, column g), fullest bin = 1");
  StartupRegion::declare(b);
  b.integer("bins", 32, 4, 256, "bins per chromaticity axis")
      .integer("min_intensity", 10, 0, 255, "darker pixels (mean of R, G, B) are not counted")
      .number("surround", 0, 0, 5, "> 0: P(region given colour) against the ring this many region sizes around it")
      .integer("intensity_bins", 0, 0, 64, "> 0: an r–g–I histogram with this many intensity bins (0: r–g)")
      .event("model.built", {"kind", "region", "bins", "pixels", "peak"}, "a model was built from the startup region");
  return b;
}

void HistogramModel::configure(const Params& p) {
  bins_ = p.get<int>("bins");
  min_intensity_ = p.get<int>("min_intensity");
  surround_ = p.get<double>("surround");
  intensity_bins_ = p.get<int>("intensity_bins");
  startup_.configure(p);
  model_ = cv::Mat();
}

void HistogramModel::update(const Params& p) { startup_.update(p); }

cv::Mat HistogramModel::counts(const cv::Mat& bgr, const cv::Mat& keep, int& pixels) const {
  if (intensity_bins_ > 0) {
    cv::Mat hist = cv::Mat::zeros(intensity_bins_ * bins_, bins_, CV_32FC1);
    const cv::Mat index = rgi_bin_index(bgr, bins_, intensity_bins_, min_intensity_);
    auto* h = hist.ptr<float>();
    pixels = 0;
    for (int y = 0; y < index.rows; ++y)
      for (int x = 0; x < index.cols; ++x) {
        const int i = index.at<int>(y, x);
        if (i >= 0 && (keep.empty() || keep.at<uchar>(y, x))) ++h[i], ++pixels;
      }
    return hist;
  }
  cv::Mat rg, valid;
  rg_chromaticity(bgr, min_intensity_, rg, valid);
  if (!keep.empty()) valid &= keep;
  pixels = cv::countNonZero(valid);
  if (pixels == 0) return cv::Mat::zeros(bins_, bins_, CV_32FC1);
  RgHistogramAxes axes;
  const int sizes[2] = {bins_, bins_};
  cv::Mat hist;
  cv::calcHist(&rg, 1, axes.channels, valid, hist, 2, sizes, axes.ranges);
  return hist;
}

cv::Mat HistogramModel::discriminative(const cv::Mat& frame, const cv::Rect& region, const cv::Mat& hist,
                                       int pixels) const {
  const int gx = static_cast<int>(std::lround(region.width * surround_));
  const int gy = static_cast<int>(std::lround(region.height * surround_));
  const cv::Rect outer = cv::Rect(region.x - gx, region.y - gy, region.width + 2 * gx, region.height + 2 * gy) &
                         cv::Rect(0, 0, frame.cols, frame.rows);
  cv::Mat ring_only(outer.size(), CV_8UC1, cv::Scalar(255));
  ring_only(region - outer.tl()).setTo(0);
  int ring = 0;
  const cv::Mat around = counts(frame(outer), ring_only, ring);
  const cv::Mat h_r = hist / pixels, h_b = around / std::max(ring, 1);
  cv::Mat p;
  cv::divide(h_r, h_r + h_b, p);  // 0 / 0 gives 0 (OpenCV's divide)
  p.setTo(0, hist == 0);
  return p;
}

void HistogramModel::process(Context& ctx) {
  const cv::Mat* in = ctx.in(kImage);
  if (!in) return;
  if (in->type() != CV_8UC3)
    throw std::runtime_error("color.histogram_model expects a BGR8 image, got type " + std::to_string(in->type()));
  if (auto region = startup_.due(ctx.packet(kRegion.index), in->size())) {
    int pixels = 0;
    const cv::Mat hist = counts((*in)(*region), cv::Mat(), pixels);
    if (pixels == 0)
      throw std::runtime_error("color.histogram_model: no pixel of the startup region is brighter than min_intensity " +
                               std::to_string(min_intensity_));
    double peak = 0;
    cv::Point at;
    cv::minMaxLoc(hist, nullptr, &peak, nullptr, &at);
    cv::Mat scaled;  // a new buffer: `model_ = hist / peak` would write into the one sent before
    if (surround_ > 0) scaled = discriminative(*in, *region, hist, pixels);
    else hist.convertTo(scaled, CV_32F, 1.0 / peak);
    model_ = scaled;
    const auto centre = [&](int i) { return (i + 0.5) / bins_; };
    ctx.emit("model.built", {{"kind", intensity_bins_ > 0 ? "rgi_histogram" : "rg_histogram"},
                             {"region", {region->x, region->y, region->width, region->height}},
                             {"bins", bins_},
                             {"pixels", pixels},
                             {"peak", {centre(at.y % bins_), centre(at.x)}}});
  }
  if (!model_.empty()) ctx.out(kModel, model_);
}

}  // namespace fovea::ops
