#include "operators/track/foreground.hpp"

#include <opencv2/imgproc.hpp>

#include "operators/color/startup_region.hpp"
#include "operators/track/work_window.hpp"

namespace fovea::ops {

NodeSpec Foreground::spec() {
  return SpecBuilder("track.foreground", "What moves before a still camera: running-average background difference.")
      .input(kImage, "image", InputMode::trigger, "BGR8 or mono8 frame")
      .input(kWeight, "weight", InputMode::trigger, "mono8 image passed on inside the foreground", true)
      .input(kRoi, "roi", InputMode::latest, "only around the first blob's bbox (feedback from the tracker)", true)
      .output(kMask, "mask", "mono8: 255 on the foreground (dilated)")
      .output(kOut, "image", "mono8: weight inside the foreground (without weight: the mask)")
      .number("alpha", 0.05, 0, 1, "background learning rate per frame", true)
      .number("threshold", 18, 0, 255, "grey-level difference of a foreground pixel", true)
      .integer("dilate", 2, 0, 50, "disk radius (px) the foreground grows by", true)
      .number("roi_scale", 3, 1, 20, "the roi box is scaled by this about its centre", true)
      .integer("roi_margin", 16, 0, 1000, "and grown by this many pixels on every side", true)
      .param({"region",
              ParamType::any_json,
              json::array(),
              {},
              {},
              {},
              "startup region [x, y, w, h]: background unknown until the roi has left it ([] = none)",
              false});
}

void Foreground::configure(const Params& p) {
  update(p);
  start_ = parse_region(p.at("region"), "track.foreground: region");
  background_.release();
  known_.release();
}

void Foreground::update(const Params& p) {
  alpha_ = p.get<double>("alpha");
  threshold_ = p.get<double>("threshold");
  dilate_ = p.get<int>("dilate");
  roi_scale_ = p.get<double>("roi_scale");
  roi_margin_ = p.get<int>("roi_margin");
}

void Foreground::process(Context& ctx) {
  const cv::Mat* image = ctx.in(kImage);
  if (!image) return;
  if (image->type() != CV_8UC3 && image->type() != CV_8UC1)
    throw std::runtime_error("track.foreground expects a BGR8 or mono8 frame, got type " +
                             std::to_string(image->type()));
  const cv::Mat* weight = ctx.in(kWeight);
  if (weight && (weight->type() != CV_8UC1 || weight->size() != image->size()))
    throw std::runtime_error("track.foreground: weight must be mono8 and the frame's size");
  auto grey_of = [&](const cv::Rect& r) {
    cv::Mat grey, grey32;
    if (image->type() == CV_8UC3) cv::cvtColor((*image)(r), grey, cv::COLOR_BGR2GRAY);
    else grey = (*image)(r);
    grey.convertTo(grey32, CV_32F);  // float background: slow drifts are not rounded away
    return grey32;
  };
  const cv::Rect all(0, 0, image->cols, image->rows);
  if (background_.size() != image->size()) {
    background_ = grey_of(all);
    known_ = cv::Mat(image->size(), CV_8UC1, cv::Scalar(255));
    if (start_) known_(*start_ & all).setTo(0);
  }
  const Blobs* roi = ctx.in(kRoi);
  const cv::Rect window = work_window(roi, roi_scale_, roi_margin_, image->size());
  cv::Mat mask = cv::Mat::zeros(image->size(), CV_8UC1);
  if (window.area() > 0) {
    const cv::Mat grey32 = grey_of(window);
    cv::Mat bg = background_(window), diff, fg;
    cv::absdiff(grey32, bg, diff);
    cv::compare(diff, threshold_, fg, cv::CMP_GT);
    if (start_) {
      // Unknown background: the startup region's pixels the person (the roi box) has left are
      // seen now; the rest stays foreground.
      cv::Mat known = known_(window), left = cv::Mat(window.size(), CV_8UC1, cv::Scalar(255));
      if (roi && !roi->empty()) {
        const auto& b = roi->front().bbox;
        left((cv::Rect(b[0], b[1], b[2], b[3]) - window.tl()) & cv::Rect(0, 0, window.width, window.height)).setTo(0);
      } else {
        left.setTo(0);
      }
      const cv::Mat seen = left & (known == 0);
      grey32.copyTo(bg, seen);
      known.setTo(255, seen);
      fg.setTo(0, seen);
      fg.setTo(255, known == 0);
    }
    // The background learns slower under the foreground, so a person who stops fades out slowly.
    cv::Mat still;
    cv::bitwise_not(fg, still);
    cv::accumulateWeighted(grey32, bg, alpha_, still);
    cv::accumulateWeighted(grey32, bg, alpha_ / 4, fg);
    if (dilate_ > 0)
      cv::dilate(fg, fg, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * dilate_ + 1, 2 * dilate_ + 1)));
    fg.copyTo(mask(window));
  }
  cv::Mat out;
  if (weight) {
    out = cv::Mat::zeros(image->size(), CV_8UC1);
    weight->copyTo(out, mask);
  } else {
    out = mask;
  }
  ctx.out(kMask, std::move(mask));
  ctx.out(kOut, std::move(out));
}

}  // namespace fovea::ops
