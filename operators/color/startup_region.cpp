#include "operators/color/startup_region.hpp"

namespace fovea::ops {

std::optional<cv::Rect> parse_region(const json& value, const std::string& where) {
  if (value.is_array() && value.empty()) return std::nullopt;
  bool ok = value.is_array() && value.size() == 4;
  for (size_t i = 0; ok && i < 4; ++i) ok = value[i].is_number();
  if (ok && (value[2].get<double>() < 1 || value[3].get<double>() < 1)) ok = false;
  if (!ok)
    throw ConfigError(where + ": expected [x, y, w, h] in pixels with w, h >= 1, or [] for the default region; got " +
                      value.dump());
  return cv::Rect(value[0].get<int>(), value[1].get<int>(), value[2].get<int>(), value[3].get<int>());
}

SpecBuilder& StartupRegion::declare(SpecBuilder& b) {
  b.param({"region", ParamType::any_json, json::array(), {}, {}, {},
           "startup region [x, y, w, h] (pixels); [] = the middle quarter of the width, third of the height", true});
  b.flag("rebuild", false, "set to true to build the model again from the next frame", true);
  return b;
}

void StartupRegion::configure(const Params& p) {
  param_ = p.at("region");
  region_ = parse_region(param_, "region");
  pending_ = true;
}

void StartupRegion::update(const Params& p) {
  if (p.at("region") != param_) configure(p);
  if (p.get<bool>("rebuild")) pending_ = true;
}

std::optional<cv::Rect> StartupRegion::due(const Packet& input, const cv::Size& frame) {
  if (input && input.identity() != last_input_) {
    last_input_ = input.identity();
    const JsonValue* v = input.try_as<JsonValue>();
    const json& j = v && v->value.is_object() && v->value.contains("region") ? v->value.at("region")
                                                                              : (v ? v->value : json());
    try {
      region_ = parse_region(j, "region input");
    } catch (const ConfigError& e) {
      throw std::runtime_error(e.what());  // a bad packet is a runtime failure, not a configuration one
    }
    pending_ = true;
  }
  if (!pending_) return std::nullopt;
  cv::Rect r = region_ ? *region_
                       : cv::Rect(frame.width * 3 / 8, frame.height / 3, std::max(1, frame.width / 4),
                                  std::max(1, frame.height / 3));
  cv::Rect clipped = r & cv::Rect(cv::Point(0, 0), frame);
  if (clipped.empty())
    throw std::runtime_error("region [" + std::to_string(r.x) + ", " + std::to_string(r.y) + ", " +
                             std::to_string(r.width) + ", " + std::to_string(r.height) + "] lies outside the " +
                             std::to_string(frame.width) + "x" + std::to_string(frame.height) + " frame");
  pending_ = false;
  return clipped;
}

}  // namespace fovea::ops
