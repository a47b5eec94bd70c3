#include "operators/track/foreground.hpp"

#include <opencv2/imgproc.hpp>

namespace fovea::ops {

NodeSpec Foreground::spec() {
  return SpecBuilder("track.foreground", "What moves before a still camera: running-average background difference.")
      .input(kImage, "image", InputMode::trigger, "BGR8 or mono8 frame")
      .input(kWeight, "weight", InputMode::trigger, "mono8 image passed on inside the foreground", true)
      .output(kMask, "mask", "mono8: 255 on the foreground (dilated)")
      .output(kOut, "image", "mono8: weight inside the foreground (without weight: the mask)")
      .number("alpha", 0.05, 0, 1, "background learning rate per frame", true)
      .number("threshold", 18, 0, 255, "grey-level difference of a foreground pixel", true)
      .integer("dilate", 2, 0, 50, "disk radius (px) the foreground grows by", true);
}

void Foreground::configure(const Params& p) {
  update(p);
  background_.release();
}

void Foreground::update(const Params& p) {
  alpha_ = p.get<double>("alpha");
  threshold_ = p.get<double>("threshold");
  dilate_ = p.get<int>("dilate");
}

void Foreground::process(Context& ctx) {
  const cv::Mat* image = ctx.in(kImage);
  if (!image) return;
  cv::Mat grey;
  if (image->type() == CV_8UC3) cv::cvtColor(*image, grey, cv::COLOR_BGR2GRAY);
  else if (image->type() == CV_8UC1) grey = *image;
  else throw std::runtime_error("track.foreground expects a BGR8 or mono8 frame, got type " + std::to_string(image->type()));
  const cv::Mat* weight = ctx.in(kWeight);
  if (weight && (weight->type() != CV_8UC1 || weight->size() != grey.size()))
    throw std::runtime_error("track.foreground: weight must be mono8 and the frame's size");
  cv::Mat grey32;
  grey.convertTo(grey32, CV_32F);
  if (background_.size() != grey.size()) background_ = grey32.clone();

  cv::Mat diff, mask;
  cv::absdiff(grey32, background_, diff);  // float background: slow drifts are not rounded away
  cv::compare(diff, threshold_, mask, cv::CMP_GT);
  // The background learns slower under the foreground, so a person who stops fades out slowly.
  cv::Mat still;
  cv::bitwise_not(mask, still);
  cv::accumulateWeighted(grey32, background_, alpha_, still);
  cv::accumulateWeighted(grey32, background_, alpha_ / 4, mask);
  if (dilate_ > 0)
    cv::dilate(mask, mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * dilate_ + 1, 2 * dilate_ + 1)));
  cv::Mat out;
  if (weight) {
    out = cv::Mat::zeros(grey.size(), CV_8UC1);
    weight->copyTo(out, mask);
  } else {
    out = mask;
  }
  ctx.out(kMask, std::move(mask));
  ctx.out(kOut, std::move(out));
}

}  // namespace fovea::ops
