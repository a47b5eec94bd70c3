#include "operators/color/backproject.hpp"

#include <opencv2/imgproc.hpp>

#include "operators/color/chromaticity.hpp"

namespace fovea::ops {

NodeSpec Backproject::spec() {
  return SpecBuilder("color.backproject", "Backprojects an r–g histogram model: 8-bit probability image of a frame.")
      .input(kImage, "image", InputMode::trigger, "BGR8 frame")
      .input(kModel, "model", InputMode::trigger, "r–g histogram (color.histogram_model)")
      .output(kOut, "image", "mono8 probability image (model value × 255, small values removed)")
      .integer("threshold", 20, 0, 255, "values below are set to 0", true)
      .integer("min_intensity", 10, 0, 255, "darker pixels (mean of R, G, B) get 0");
}

void Backproject::configure(const Params& p) {
  threshold_ = p.get<int>("threshold");
  min_intensity_ = p.get<int>("min_intensity");
}

void Backproject::process(Context& ctx) {
  const cv::Mat* in = ctx.in(kImage);
  const cv::Mat* model = ctx.in(kModel);
  if (!in || !model) return;
  if (in->type() != CV_8UC3)
    throw std::runtime_error("color.backproject expects a BGR8 image, got type " + std::to_string(in->type()));
  if (model->type() != CV_32FC1 || model->rows != model->cols || model->rows < 1)
    throw std::runtime_error("color.backproject expects a square float32 r–g histogram as model, got " +
                             std::to_string(model->rows) + "x" + std::to_string(model->cols) + " of type " +
                             std::to_string(model->type()));
  cv::Mat rg, valid, likelihood, prob;
  rg_chromaticity(*in, min_intensity_, rg, valid);
  RgHistogramAxes axes;
  // The backprojection of a float image is float; saturate_cast rounds it to 8 bits.
  cv::calcBackProject(&rg, 1, axes.channels, *model, likelihood, axes.ranges, 255.0);
  likelihood.convertTo(prob, CV_8U);
  prob.setTo(0, valid == 0);
  if (threshold_ > 0) cv::threshold(prob, prob, threshold_ - 1, 0, cv::THRESH_TOZERO);
  ctx.out(kOut, std::move(prob));
}

}  // namespace fovea::ops
