#include "operators/color/backproject.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "operators/color/chromaticity.hpp"
#include "operators/color/histogram_model.hpp"
#include "operators/track/work_window.hpp"

namespace fovea::ops {

NodeSpec Backproject::spec() {
  return SpecBuilder("color.backproject", "Backprojects an r–g histogram model: 8-bit probability image of a frame.")
      .input(kImage, "image", InputMode::trigger, "BGR8 frame")
      .input(kModel, "model", InputMode::trigger, "r–g histogram (color.histogram_model)")
      .input(kRoi, "roi", InputMode::latest, "only around the first blob's bbox (feedback from the tracker)", true)
      .output(kOut, "image", "mono8 probability image (model value × 255, small values removed)")
      .integer("threshold", 20, 0, 255, "values below are set to 0", true)
      .integer("min_intensity", 10, 0, 255, "darker pixels (mean of R, G, B) get 0")
      .number("roi_scale", 3, 1, 20, "the roi box is scaled by this about its centre", true)
      .integer("roi_margin", 16, 0, 1000, "and grown by this many pixels on every side", true);
}

void Backproject::configure(const Params& p) {
  update(p);
  min_intensity_ = p.get<int>("min_intensity");
}

void Backproject::update(const Params& p) {
  threshold_ = p.get<int>("threshold");
  roi_scale_ = p.get<double>("roi_scale");
  roi_margin_ = p.get<int>("roi_margin");
}

void Backproject::process(Context& ctx) {
  const cv::Mat* in = ctx.in(kImage);
  const cv::Mat* model = ctx.in(kModel);
  if (!in || !model) return;
  if (in->type() != CV_8UC3)
    throw std::runtime_error("color.backproject expects a BGR8 image, got type " + std::to_string(in->type()));
  if (model->type() != CV_32FC1 || model->cols < 1 || model->rows % model->cols != 0 || !model->isContinuous())
    throw std::runtime_error(
        "color.backproject expects a float32 r–g histogram (bins × bins) or r–g–I one (k·bins × bins) as model, got " +
        std::to_string(model->rows) + "x" + std::to_string(model->cols) + " of type " + std::to_string(model->type()));
  const cv::Rect window = work_window(ctx.in(kRoi), roi_scale_, roi_margin_, in->size());
  cv::Mat rg, valid, likelihood, prob;
  if (window.area() > 0 && model->rows != model->cols) {
    // r–g–I: look every pixel's bin up in the model (rgi_bin_index bins as the model did).
    const cv::Mat index = rgi_bin_index((*in)(window), model->cols, model->rows / model->cols, min_intensity_);
    prob = cv::Mat(window.size(), CV_8UC1);
    const float* m = model->ptr<float>();
    for (int y = 0; y < index.rows; ++y) {
      const int* i = index.ptr<int>(y);
      uchar* out = prob.ptr<uchar>(y);
      for (int x = 0; x < index.cols; ++x) {
        const int v = i[x] < 0 ? 0 : cvRound(m[i[x]] * 255.0f);
        out[x] = static_cast<uchar>(v >= threshold_ ? std::min(v, 255) : 0);
      }
    }
  } else if (window.area() > 0) {
    rg_chromaticity((*in)(window), min_intensity_, rg, valid);
    RgHistogramAxes axes;
    // The backprojection of a float image is float; saturate_cast rounds it to 8 bits.
    cv::calcBackProject(&rg, 1, axes.channels, *model, likelihood, axes.ranges, 255.0);
    likelihood.convertTo(prob, CV_8U);
    prob.setTo(0, valid == 0);
    if (threshold_ > 0) cv::threshold(prob, prob, threshold_ - 1, 0, cv::THRESH_TOZERO);
  }
  if (window.size() == in->size()) return ctx.out(kOut, std::move(prob));
  cv::Mat out = cv::Mat::zeros(in->size(), CV_8UC1);
  if (window.area() > 0) prob.copyTo(out(window));
  ctx.out(kOut, std::move(out));
}

}  // namespace fovea::ops
