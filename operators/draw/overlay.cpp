#include "operators/draw/overlay.hpp"

#include <array>
#include <cstdint>
#include <sstream>
#include <string_view>

#include <opencv2/imgproc.hpp>

namespace fovea::ops {

namespace {

struct NamedColor {
  std::string_view name;
  cv::Scalar bgr;
};
const std::array<NamedColor, 12> kNamedColors{{
    {"red", {0, 0, 255}},      {"green", {0, 255, 0}},     {"blue", {255, 0, 0}},
    {"yellow", {0, 255, 255}}, {"orange", {0, 165, 255}},  {"magenta", {255, 0, 255}},
    {"pink", {203, 192, 255}}, {"purple", {128, 0, 128}},  {"cyan", {255, 255, 0}},
    {"brown", {42, 42, 165}},  {"white", {255, 255, 255}}, {"black", {0, 0, 0}},
}};
const std::array<cv::Scalar, 6> kPalette{{
    {255, 128, 0}, {0, 128, 255}, {128, 255, 0}, {255, 0, 128}, {0, 255, 128}, {128, 0, 255},
}};

cv::Scalar color_of(std::string_view name) {
  for (const auto& c : kNamedColors)
    if (c.name == name) return c.bgr;
  uint32_t h = 2166136261u;  // FNV-1a: the same name gets the same colour on every run
  for (char ch : name) h = (h ^ static_cast<unsigned char>(ch)) * 16777619u;
  return kPalette[h % kPalette.size()];
}

cv::Mat bgr_copy(const cv::Mat& in) {
  cv::Mat out;
  switch (in.type()) {
    case CV_8UC3: out = in.clone(); break;
    case CV_8UC1: cv::cvtColor(in, out, cv::COLOR_GRAY2BGR); break;
    case CV_8UC4: cv::cvtColor(in, out, cv::COLOR_BGRA2BGR); break;
    default:
      throw std::runtime_error("draw.overlay expects a BGR8 or mono8 image, got type " + std::to_string(in.type()));
  }
  return out;
}

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

}  // namespace

NodeSpec Overlay::spec() {
  return SpecBuilder("draw.overlay", "Draws masks, blobs and text over a frame.")
      .input(kImageIn, "image", InputMode::trigger, "BGR8 or mono8 frame")
      .input(kMasks, "masks", InputMode::trigger, "masks to tint, one colour per name", true)
      .input(kBlobs, "blobs", InputMode::trigger, "blobs to outline", true)
      .input(kText, "text", InputMode::trigger, "text for the top left", true)
      .output(kImage, "image", "BGR8 copy of the frame with the drawing")
      .number("alpha", 0.4, 0.0, 1.0, "opacity of the mask tint", true)
      .integer("thickness", 2, 1, 10, "line thickness of boxes and crosses (pixels)")
      .flag("label", true, "write each blob's colour name above its box");
}

void Overlay::configure(const Params& p) {
  alpha_ = p.get<double>("alpha");
  thickness_ = p.get<int>("thickness");
  label_ = p.get<bool>("label");
}

void Overlay::process(Context& ctx) {
  const cv::Mat* image = ctx.in(kImageIn);
  if (!image) return;
  cv::Mat canvas = bgr_copy(*image);
  if (const Masks* masks = ctx.in(kMasks)) draw_masks(canvas, *masks);
  if (const Blobs* blobs = ctx.in(kBlobs)) draw_blobs(canvas, *blobs);
  if (const Text* text = ctx.in(kText)) draw_text(canvas, text->text);
  ctx.out(kImage, std::move(canvas));
}

void Overlay::draw_masks(cv::Mat& canvas, const Masks& masks) const {
  if (alpha_ <= 0) return;
  cv::Mat tinted;
  for (const auto& m : masks) {
    if (m.mask.empty()) continue;
    if (m.mask.size() != canvas.size() || m.mask.type() != CV_8UC1)
      throw std::runtime_error("draw.overlay: mask '" + m.name + "' is not a mono8 mask of the frame's size");
    cv::addWeighted(canvas, 1 - alpha_, cv::Mat(canvas.size(), CV_8UC3, color_of(m.name)), alpha_, 0, tinted);
    tinted.copyTo(canvas, m.mask);
  }
}

void Overlay::draw_blobs(cv::Mat& canvas, const Blobs& blobs) const {
  for (const auto& b : blobs) {
    const cv::Scalar color = color_of(b.color);
    const cv::Rect box(b.bbox[0], b.bbox[1], b.bbox[2], b.bbox[3]);
    cv::rectangle(canvas, box, color, thickness_, cv::LINE_8);
    const cv::Point c(cvRound(b.centroid[0]), cvRound(b.centroid[1]));
    cv::drawMarker(canvas, c, color, cv::MARKER_CROSS, 4 * thickness_ + 3, thickness_, cv::LINE_8);
    if (label_ && !b.color.empty()) {
      const int y = box.y >= 12 ? box.y - 4 : box.y + box.height + 12;
      cv::putText(canvas, b.color, {box.x, y}, kFont, 0.4, color, 1, cv::LINE_8);
    }
  }
}

void Overlay::draw_text(cv::Mat& canvas, const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  for (int y = 16; std::getline(lines, line); y += 16) {
    cv::putText(canvas, line, {5, y}, kFont, 0.45, {0, 0, 0}, 3, cv::LINE_8);  // outline: readable on any frame
    cv::putText(canvas, line, {5, y}, kFont, 0.45, {255, 255, 255}, 1, cv::LINE_8);
  }
}

}  // namespace fovea::ops
