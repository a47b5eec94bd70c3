#include "operators/edge/canny.hpp"

#include <opencv2/imgproc.hpp>

namespace fovea::ops {

NodeSpec EdgeCanny::spec() {
  return SpecBuilder("edge.canny", "Canny edges of a grey or BGR frame, optionally only around a blob.")
      .input(kImage, "image", InputMode::trigger, "mono8 or BGR8 frame")
      .input(kRoi, "roi", InputMode::trigger, "first blob's bbox (grown by margin) limits the search", true)
      .output(kEdges, "edges", "mono8 edge image (255 on edges), 0 outside the region")
      .number("low", 50, 0, 10000, "hysteresis: weak-edge gradient threshold", true)
      .number("high", 150, 0, 10000, "hysteresis: strong-edge gradient threshold", true)
      .param({"aperture", ParamType::integer, 3, 3, 7, {}, "Sobel aperture: 3, 5 or 7", false})
      .flag("l2", false, "L2 gradient magnitude instead of |dx| + |dy|")
      .integer("margin", 16, 0, 1000, "pixels added around the roi box on every side", true);
}

void EdgeCanny::configure(const Params& p) {
  low_ = p.get<double>("low");
  high_ = p.get<double>("high");
  aperture_ = p.get<int>("aperture");
  if (aperture_ % 2 == 0) throw ConfigError("edge.canny: aperture must be 3, 5 or 7, got " + std::to_string(aperture_));
  if (low_ > high_)
    throw ConfigError("edge.canny: low (" + std::to_string(low_) + ") is above high (" + std::to_string(high_) + ")");
  l2_ = p.get<bool>("l2");
  margin_ = p.get<int>("margin");
}

cv::Rect canny_region(const Blobs* roi, int margin, cv::Size size) {
  const cv::Rect frame(0, 0, size.width, size.height);
  if (!roi || roi->empty()) return frame;
  const auto& b = roi->front().bbox;
  return cv::Rect(b[0] - margin, b[1] - margin, b[2] + 2 * margin, b[3] + 2 * margin) & frame;
}

void EdgeCanny::process(Context& ctx) {
  const cv::Mat* in = ctx.in(kImage);
  if (!in) return;
  if (in->type() != CV_8UC1 && in->type() != CV_8UC3)
    throw std::runtime_error("edge.canny expects a mono8 or BGR8 image, got type " + std::to_string(in->type()));
  const cv::Rect region = canny_region(ctx.in(kRoi), margin_, in->size());
  cv::Mat edges = cv::Mat::zeros(in->size(), CV_8UC1);
  if (region.area() > 0) {
    // Sobel needs neighbours: cut a slightly larger window and keep its inner part.
    const int pad = aperture_ / 2 + 1;
    const cv::Rect frame(0, 0, in->cols, in->rows);
    const cv::Rect window = cv::Rect(region.x - pad, region.y - pad, region.width + 2 * pad, region.height + 2 * pad) & frame;
    cv::Mat grey;
    if (in->channels() == 3) cv::cvtColor((*in)(window), grey, cv::COLOR_BGR2GRAY);
    else grey = (*in)(window);
    cv::Mat window_edges;
    cv::Canny(grey, window_edges, low_, high_, aperture_, l2_);
    window_edges(region - window.tl()).copyTo(edges(region));
  }
  ctx.out(kEdges, std::move(edges));
}

}  // namespace fovea::ops
