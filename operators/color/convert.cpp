#include "operators/color/convert.hpp"

#include <opencv2/imgproc.hpp>

namespace fovea::ops {

NodeSpec ColorConvert::spec() {
  return SpecBuilder("color.convert", "Converts BGR frames to gray, HSV or NCC chromaticity (r, g).")
      .input(kImage, "image", InputMode::trigger, "BGR8 frame")
      .output(kOut, "image", "converted frame")
      .choice("to", "gray", {"gray", "hsv", "ncc"}, "target colour space", true);
}

void ColorConvert::configure(const Params& p) {
  auto to = p.get<std::string>("to");
  to_ = to == "hsv" ? Target::hsv : to == "ncc" ? Target::ncc : Target::gray;
}

void ColorConvert::process(Context& ctx) {
  const cv::Mat* in = ctx.in(kImage);
  if (!in) return;
  if (in->type() != CV_8UC3 && !(to_ == Target::gray && in->type() == CV_8UC1))
    throw std::runtime_error("color.convert expects a BGR8 image, got type " + std::to_string(in->type()));
  cv::Mat out;
  switch (to_) {
    case Target::gray:
      if (in->channels() == 1) out = *in;
      else cv::cvtColor(*in, out, cv::COLOR_BGR2GRAY);
      break;
    case Target::hsv: cv::cvtColor(*in, out, cv::COLOR_BGR2HSV); break;
    case Target::ncc: {
      cv::Mat f;
      in->convertTo(f, CV_32FC3);
      std::vector<cv::Mat> bgr;
      cv::split(f, bgr);
      cv::Mat sum = bgr[0] + bgr[1] + bgr[2];
      cv::Mat inv;
      cv::divide(1.0, sum, inv);
      inv.setTo(0, sum == 0);  // float divide gives inf there (IEEE), and 0 * inf = NaN
      std::vector<cv::Mat> rg{bgr[2].mul(inv), bgr[1].mul(inv)};
      cv::merge(rg, out);
      break;
    }
  }
  ctx.out(kOut, std::move(out));
}

}  // namespace fovea::ops
