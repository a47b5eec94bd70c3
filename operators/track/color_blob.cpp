#include "operators/track/color_blob.hpp"

#include <opencv2/imgproc.hpp>

#include "operators/color/startup_region.hpp"

namespace fovea::ops {

NodeSpec ColorBlobTracker::spec() {
  return SpecBuilder("track.color_blob", "Tracks the person in a colour mask or probability image; lost/found events.")
      .input(kMasks, "masks", InputMode::trigger, "binary image (color.ncc_model): largest blob", true)
      .input(kImage, "image", InputMode::trigger, "mono8 probability image (color.backproject): mean-shift", true)
      .input(kFrame, "frame", InputMode::trigger, "with identity: the BGR8 frame of the probability image", true)
      .input(kAnchor, "anchor", InputMode::latest, "with person: a person box refining the last detection (feedback)",
             true)
      .output(kBlobs, "blobs", "the person as one blob, or an empty list when not found")
      .output(kPerson, "person", "with `person`: the blob with the person's box moved along (empty otherwise)")
      .text("mask", "", "named mask to use; \"\" = the first")
      .integer("min_pixels", 50, 1, 1e8, "smaller detections count as a miss")
      .integer("lost_frames", 5, 0, 1000, "person.lost after more than this many misses in a row")
      .number("window", 1.5, 1, 10, "probability image: search window = last box scaled by this")
      .integer("iterations", 10, 1, 100, "probability image: mean-shift steps per frame")
      .choice("motion", "none", {"none", "constant_velocity"}, "predict the search window from the last two positions")
      .number("smoothing", 1, 0, 1, "constant_velocity: weight of the newest displacement in the velocity")
      .choice("size", "support", {"support", "region"},
              "probability image: the blob's box is the support's bounding box, or keeps the region's size")
      .param({"person",
              ParamType::any_json,
              json::array(),
              {},
              {},
              {},
              "the whole person's startup box [x, y, w, h] for the person output ([] = none)",
              false})
      .number("occlusion", 0, 0, 1, "a detection with less mass than this × the mean mass is a miss (0 = off)")
      .number("redetect_mass", 0, 0, 1,
              "size region, after person.lost: a detection needs this × the mean mass before the loss (0 = any)")
      .flag("redetect_near", false,
            "probability image, after person.lost: search where the track was lost first; the whole image only "
            "after lost_frames + 1 more misses and when nothing is there")
      .number("identity", 0, 0, 1,
              "size region: a detection less like the person than this × its recent similarity is a miss (0 = off)")
      .number("identity_sampling", 0, 0, 1e6,
              "size region: a detection less like the person than this × the sampling expectation of 1 − BC is a "
              "miss (0 = off)")
      .text("color", "person", "the output blob's color field")
      .param({"region",
              ParamType::any_json,
              json::array(),
              {},
              {},
              {},
              "probability image: first search window [x, y, w, h] ([] = whole image)",
              false})
      .event("person.lost", {"missed", "x", "y"}, "missed more than lost_frames frames in a row (x, y: last seen)")
      .event("person.found", {"x", "y", "missed"}, "detected again after person.lost");
}

void ColorBlobTracker::configure(const Params& p) {
  mask_name_ = p.get<std::string>("mask");
  color_ = p.get<std::string>("color");
  min_pixels_ = p.get<int>("min_pixels");
  lost_frames_ = p.get<int>("lost_frames");
  window_ = p.get<double>("window");
  iterations_ = p.get<int>("iterations");
  motion_ = p.get<std::string>("motion") == "constant_velocity";
  smoothing_ = p.get<double>("smoothing");
  occlusion_ = p.get<double>("occlusion");
  redetect_mass_ = p.get<double>("redetect_mass");
  redetect_near_ = p.get<bool>("redetect_near");
  mean_mass_ = 0;
  start_ = parse_region(p.at("region"), "track.color_blob: region");
  fixed_size_ = p.get<std::string>("size") == "region";
  person_ = parse_region(p.at("person"), "track.color_blob: person");
  identity_.configure(p.get<double>("identity"), p.get<double>("identity_sampling"));
  if (identity_.enabled() && !fixed_size_)
    throw ConfigError("track.color_blob: identity and identity_sampling need size \"region\"");
  if (person_ && !start_) throw ConfigError("track.color_blob: person needs a region");
  if (fixed_size_ && !start_) throw ConfigError("track.color_blob: size \"region\" needs a region");
  last_.reset();
  velocity_ = {0, 0};
  missed_ = 0;
  lost_ = false;
}

cv::Point2d ColorBlobTracker::predicted() const {
  const cv::Point2d at(last_->centroid[0], last_->centroid[1]);
  return motion_ ? at + velocity_ * (missed_ + 1) : at;
}

void ColorBlobTracker::follow_anchor(Context& ctx) {
  const Blobs* a = ctx.in(kAnchor);
  if (!a || a->empty() || !last_ || lost_ || missed_ > 0) return;
  if (!person_) throw std::runtime_error("track.color_blob: the anchor input needs the person parameter");
  // The anchor is a person box; this tracker's box is region-sized, offset from it as region
  // is from person in the startup frame.
  const auto& p = a->front().bbox;
  const double cx = p[0] + p[2] / 2.0 - (person_->x + person_->width / 2.0) + (start_->x + start_->width / 2.0);
  const double cy = p[1] + p[3] / 2.0 - (person_->y + person_->height / 2.0) + (start_->y + start_->height / 2.0);
  const double dx = cx - (last_->bbox[0] + last_->bbox[2] / 2.0), dy = cy - (last_->bbox[1] + last_->bbox[3] / 2.0);
  last_->bbox[0] += static_cast<int>(std::lround(dx));
  last_->bbox[1] += static_cast<int>(std::lround(dy));
  last_->centroid = {last_->centroid[0] + dx, last_->centroid[1] + dy};
}

bool ColorBlobTracker::same_person(Context& ctx, const Blob& b) {
  if (!identity_.enabled()) return true;
  const cv::Mat* frame = ctx.in(kFrame);
  if (!frame || frame->type() != CV_8UC3)
    throw std::runtime_error("track.color_blob: identity needs the BGR8 frame on the frame input");
  candidate_ = identity_.measure(*frame, cv::Rect(b.bbox[0], b.bbox[1], b.bbox[2], b.bbox[3]));
  return identity_.passes(candidate_);
}

std::optional<Blob> ColorBlobTracker::at_prediction(Context& ctx, const cv::Mat& prob) {
  // Mean-shift settled on someone else: the window slid off the person (onto a neighbour, or down
  // its own body onto the legs). The person may still be where the motion predicts; take the
  // region's box there, without mean-shift steps, if it passes the mass and identity tests.
  if (!last_ || lost_) return std::nullopt;
  const cv::Point2d c = predicted();
  const cv::Rect box(cvRound(c.x - start_->width / 2.0), cvRound(c.y - start_->height / 2.0), start_->width,
                     start_->height);
  std::optional<Blob> b = settle(prob, box & cv::Rect(0, 0, prob.cols, prob.rows), occlusion_ * mean_mass_, 0);
  if (b && !same_person(ctx, *b)) b.reset();
  return b;
}

void ColorBlobTracker::detected(Context& ctx, const Blob& b) {
  if (lost_) ctx.emit("person.found", {{"x", b.centroid[0]}, {"y", b.centroid[1]}, {"missed", missed_}});
  if (last_ && !lost_) {
    const double frames = missed_ + 1;
    const cv::Point2d measured((b.centroid[0] - last_->centroid[0]) / frames,
                               (b.centroid[1] - last_->centroid[1]) / frames);
    velocity_ = smoothing_ * measured + (1 - smoothing_) * velocity_;
  } else {
    velocity_ = {0, 0};
  }
  last_ = b;
  missed_ = 0;
  lost_ = false;
  // Clearly seen (not partly hidden, not half on a neighbour): as much colour as usual, or more.
  identity_.learn(candidate_, mass_ >= mean_mass_);
  mean_mass_ = mean_mass_ > 0 ? 0.9 * mean_mass_ + 0.1 * mass_ : mass_;
  ctx.out(kBlobs, Blobs{b});
  out_person(ctx, b);
}

void ColorBlobTracker::out_person(Context& ctx, const Blob& b) const {
  if (!person_) return ctx.out(kPerson, Blobs{});
  Blob p = b;
  const double dx = b.bbox[0] + b.bbox[2] / 2.0 - (start_->x + start_->width / 2.0);
  const double dy = b.bbox[1] + b.bbox[3] / 2.0 - (start_->y + start_->height / 2.0);
  p.bbox = {person_->x + static_cast<int>(std::lround(dx)), person_->y + static_cast<int>(std::lround(dy)),
            person_->width, person_->height};
  ctx.out(kPerson, Blobs{p});
}

void ColorBlobTracker::missed(Context& ctx) {
  ++missed_;
  if (!lost_ && last_ && missed_ > lost_frames_) {
    lost_ = true;
    ctx.emit("person.lost", {{"missed", missed_}, {"x", last_->centroid[0]}, {"y", last_->centroid[1]}});
  }
  ctx.out(kBlobs, Blobs{});
  if (motion_ && last_ && !lost_) {
    // Coasting: the last blob moved to the prediction.
    Blob p = *last_;
    const cv::Point2d c = velocity_ * missed_;  // this frame's prediction
    p.bbox[0] += static_cast<int>(std::lround(c.x));
    p.bbox[1] += static_cast<int>(std::lround(c.y));
    p.centroid = {last_->centroid[0] + c.x, last_->centroid[1] + c.y};
    p.size = 0;
    out_person(ctx, p);
  } else {
    ctx.out(kPerson, Blobs{});
  }
}

void ColorBlobTracker::process(Context& ctx) {
  std::optional<Blob> found;
  candidate_ = {};
  if (const Masks* masks = ctx.in(kMasks)) {
    const NamedMask* m = nullptr;
    for (const auto& nm : *masks)
      if (mask_name_.empty() || nm.name == mask_name_) {
        m = &nm;
        break;
      }
    if (!m) throw std::runtime_error("track.color_blob: no mask named \"" + mask_name_ + "\" in the input");
    if (!m->mask.empty() && m->mask.type() != CV_8UC1)
      throw std::runtime_error("track.color_blob expects 8-bit masks, got type " + std::to_string(m->mask.type()));
    if (!m->mask.empty()) found = largest_blob(m->mask);
  } else if (const cv::Mat* prob = ctx.in(kImage)) {
    if (prob->type() != CV_8UC1)
      throw std::runtime_error("track.color_blob expects a mono8 probability image, got type " +
                               std::to_string(prob->type()));
    follow_anchor(ctx);
    found = mean_shift(*prob);
    if (found && !same_person(ctx, *found)) found = at_prediction(ctx, *prob);  // someone else
  } else {
    return;
  }
  if (found) {
    found->color = color_;
    detected(ctx, *found);
  } else {
    missed(ctx);
  }
}

}  // namespace fovea::ops
