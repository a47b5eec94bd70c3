#include "operators/morph/filter.hpp"

namespace fovea::ops {

namespace {

cv::MorphTypes morph_op(const std::string& op) {
  if (op == "erode") return cv::MORPH_ERODE;
  if (op == "dilate") return cv::MORPH_DILATE;
  if (op == "close") return cv::MORPH_CLOSE;
  return cv::MORPH_OPEN;
}

cv::MorphShapes kernel_shape(const std::string& shape) {
  if (shape == "rect") return cv::MORPH_RECT;
  if (shape == "cross") return cv::MORPH_CROSS;
  return cv::MORPH_ELLIPSE;
}

}  // namespace

NodeSpec MorphFilter::spec() {
  return SpecBuilder("morph.filter", "Erodes, dilates, opens or closes masks or an image.")
      .input(kMasksIn, "masks", InputMode::trigger, "named masks to filter", true)
      .input(kImageIn, "image", InputMode::trigger, "image to filter", true)
      .output(kMasks, "masks", "filtered masks, same names and order")
      .output(kImage, "image", "filtered image")
      .choice("op", "open", {"erode", "dilate", "open", "close"}, "morphological operation", true)
      .integer("size", 3, 1, 99, "kernel width and height (pixels)")
      .choice("shape", "ellipse", {"rect", "ellipse", "cross"}, "kernel shape")
      .integer("iterations", 1, 1, 20, "times the operation is applied");
}

void MorphFilter::configure(const Params& p) {
  op_ = morph_op(p.get<std::string>("op"));
  const int size = p.get<int>("size");
  kernel_ = cv::getStructuringElement(kernel_shape(p.get<std::string>("shape")), cv::Size(size, size));
  iterations_ = p.get<int>("iterations");
}

cv::Mat MorphFilter::apply(const cv::Mat& src) const {
  cv::Mat dst;
  if (!src.empty()) cv::morphologyEx(src, dst, op_, kernel_, cv::Point(-1, -1), iterations_);
  return dst;
}

void MorphFilter::process(Context& ctx) {
  if (const Masks* masks = ctx.in(kMasksIn)) {
    Masks out;
    out.reserve(masks->size());
    for (const auto& m : *masks) out.push_back({m.name, apply(m.mask)});
    ctx.out(kMasks, std::move(out));
  }
  if (const cv::Mat* image = ctx.in(kImageIn)) ctx.out(kImage, apply(*image));
}

}  // namespace fovea::ops
