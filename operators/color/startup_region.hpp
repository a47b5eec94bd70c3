#pragma once
// The startup region of a colour model (paper §4.1): the person stands in a predefined part of the
// image while the model is built. Shared by color.ncc_model and color.histogram_model: the
// `region` and `rebuild` parameters, the optional `region` input, and when a model is due.

#include <optional>

#include <opencv2/core.hpp>

#include "engine/node.hpp"

namespace fovea::ops {

// [x, y, w, h] in pixels, or [] for the default: the middle quarter of the width and third of the
// height. Throws ConfigError (configure) naming `where` when the value is not such an array.
std::optional<cv::Rect> parse_region(const json& value, const std::string& where);

class StartupRegion {
 public:
  // Adds `region` (json, dynamic) and `rebuild` (bool, dynamic) to a spec.
  static SpecBuilder& declare(SpecBuilder& b);
  // configure(): reads the parameters; the next frame builds a model.
  void configure(const Params& p);
  // update(): a changed region, or rebuild = true, builds a model on the next frame.
  void update(const Params& p);
  // The region to build a model from in this frame, clipped to `frame`, or nullopt when no model
  // is due. `input` is the optional region input's packet: a new one (an ordinary json array or
  // {"region": [...]}) is due at once. Throws std::runtime_error when the region misses the frame.
  std::optional<cv::Rect> due(const Packet& input, const cv::Size& frame);
  // No model is due until the region changes or a rebuild is asked for (a stored model is used).
  void skip() { pending_ = false; }

 private:
  json param_;
  std::optional<cv::Rect> region_;  // nullopt: the default region of the frame
  const void* last_input_ = nullptr;
  bool pending_ = true;
};

}  // namespace fovea::ops
