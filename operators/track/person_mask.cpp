#include "operators/track/person_mask.hpp"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace fovea::ops {

namespace {

// 255 on `r` (clipped to the frame), only where `gate` is non-zero when there is one.
void fill(cv::Mat& mask, const cv::Rect& r, const cv::Mat* gate) {
  const cv::Rect in = r & cv::Rect(0, 0, mask.cols, mask.rows);
  if (in.empty()) return;
  if (gate) mask(in).setTo(255, (*gate)(in));
  else mask(in).setTo(255);
}

}  // namespace

void add_person_mask(cv::Mat& mask, const Blob& blob, const cv::Mat& support, const PersonMaskShape& shape,
                     const cv::Mat* gate) {
  const int dilate = shape.dilate;
  const cv::Rect frame(0, 0, support.cols, support.rows);
  const cv::Rect box = cv::Rect(blob.bbox[0], blob.bbox[1], blob.bbox[2], blob.bbox[3]) & frame;
  if (box.empty()) return;
  // The segmentation inside the box, grown by a disk: the crop keeps `dilate` pixels of room.
  const cv::Rect area =
      cv::Rect(box.x - dilate, box.y - dilate, box.width + 2 * dilate, box.height + 2 * dilate) & frame;
  cv::Mat inside = cv::Mat::zeros(area.size(), CV_8UC1);
  cv::Mat(support(box) != 0).copyTo(inside(box - area.tl()));
  if (dilate > 0)
    cv::dilate(inside, inside, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * dilate + 1, 2 * dilate + 1)));
  cv::Mat dst = mask(area);
  cv::bitwise_or(dst, inside, dst);
  const int hw = static_cast<int>(std::lround(box.width * shape.head_width));
  const int hh = static_cast<int>(std::lround(box.height * shape.head_height));
  if (hw > 0 && hh > 0) fill(mask, cv::Rect(box.x + (box.width - hw) / 2, box.y - hh, hw, hh), gate);
  const int lw = static_cast<int>(std::lround(box.width * shape.legs_width));
  const int lh = static_cast<int>(std::lround(box.height * shape.legs_height));
  if (lw > 0 && lh > 0) fill(mask, cv::Rect(box.x + (box.width - lw) / 2, box.y + box.height, lw, lh), gate);
}

NodeSpec PersonMask::spec() {
  return SpecBuilder(
             "track.person_mask",
             "Where the person's contour may be: the dilated colour blob plus a head rectangle (paper fig. 12).")
      .input(kBlobs, "blobs", InputMode::trigger, "where colour found the person (every blob counts)")
      .input(kSupport, "support", InputMode::trigger, "mono8 colour segmentation of the frame (non-zero = colour)",
             true)
      .input(kMasks, "masks", InputMode::trigger, "or the segmentation as masks: the first one", true)
      .input(kGate, "gate", InputMode::trigger, "mono8: the head and legs rectangles only where non-zero", true)
      .output(kMask, "mask", "mono8: dilated blob + head rectangle (+ legs), 255; all 0 without a blob")
      .output(kRoi, "roi", "the mask's bounding box as one blob (empty without a blob)")
      .integer("dilate", 6, 0, 100, "disk radius (px) the colour pixels grow by", true)
      .number("head_height", 0.5, 0, 3, "head rectangle height / blob box height", true)
      .number("head_width", 0.6, 0, 3, "head rectangle width / blob box width (centred)", true)
      .number("legs_height", 0, 0, 3, "rectangle below the box / box height (0 = none)", true)
      .number("legs_width", 1, 0, 3, "rectangle below the box / box width (centred)", true);
}

void PersonMask::configure(const Params& p) { update(p); }

void PersonMask::update(const Params& p) {
  shape_.dilate = p.get<int>("dilate");
  shape_.head_height = p.get<double>("head_height");
  shape_.head_width = p.get<double>("head_width");
  shape_.legs_height = p.get<double>("legs_height");
  shape_.legs_width = p.get<double>("legs_width");
}

void PersonMask::process(Context& ctx) {
  const Blobs* blobs = ctx.in(kBlobs);
  const cv::Mat* support = ctx.in(kSupport);
  if (const Masks* masks = ctx.in(kMasks); !support && masks && !masks->empty()) support = &masks->front().mask;
  if (!blobs || !support) return;
  if (support->type() != CV_8UC1)
    throw std::runtime_error("track.person_mask expects a mono8 support image, got type " +
                             std::to_string(support->type()));
  const cv::Mat* gate = ctx.in(kGate);
  if (gate && (gate->type() != CV_8UC1 || gate->size() != support->size()))
    throw std::runtime_error("track.person_mask: gate must be mono8 and the support's size");
  cv::Mat mask = cv::Mat::zeros(support->size(), CV_8UC1);
  for (const Blob& b : *blobs) add_person_mask(mask, b, *support, shape_, gate);
  Blobs roi;
  const cv::Rect r = cv::boundingRect(mask);
  if (!r.empty()) {
    Blob b;
    b.bbox = {r.x, r.y, r.width, r.height};
    b.centroid = {r.x + (r.width - 1) / 2.0, r.y + (r.height - 1) / 2.0};
    b.size = r.area();
    b.color = blobs->front().color;  // non-empty mask: there was a blob
    roi.push_back(std::move(b));
  }
  ctx.out(kMask, std::move(mask));
  ctx.out(kRoi, std::move(roi));
}

}  // namespace fovea::ops
