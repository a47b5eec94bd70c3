#include "engine/types.hpp"

#include <opencv2/core.hpp>

namespace fovea {

json to_json(const Pose& p) {
  json j = json::object();
  if (p.pan) j["pan"] = *p.pan;
  if (p.tilt) j["tilt"] = *p.tilt;
  if (p.x) j["x"] = *p.x;
  if (p.y) j["y"] = *p.y;
  if (p.heading) j["heading"] = *p.heading;
  return j;
}

json to_json(const Blob& b) {
  json j = {{"bbox", b.bbox},     {"centroid", b.centroid}, {"size", b.size},
            {"eccentricity", b.eccentricity}, {"theta", b.theta}, {"fill", b.fill},
            {"color", b.color}};
  if (b.realsize) j["realsize"] = *b.realsize;
  return j;
}

namespace {

const char* depth_name(int depth) {
  switch (depth) {
    case CV_8U: return "u8";
    case CV_8S: return "s8";
    case CV_16U: return "u16";
    case CV_16S: return "s16";
    case CV_32S: return "s32";
    case CV_32F: return "f32";
    case CV_64F: return "f64";
    default: return "other";
  }
}

// Images are summarised, never dumped: golden tests compare pixels through io.image_writer files.
json image_json(const void* v) {
  const auto& m = *static_cast<const cv::Mat*>(v);
  return {{"width", m.cols}, {"height", m.rows}, {"channels", m.channels()}, {"depth", depth_name(m.depth())}};
}

json masks_json(const void* v) {
  json out = json::array();
  for (const auto& m : *static_cast<const Masks*>(v)) {
    out.push_back({{"name", m.name}, {"width", m.mask.cols}, {"height", m.mask.rows},
                   {"pixels", m.mask.empty() ? 0 : cv::countNonZero(m.mask)}});
  }
  return out;
}

json blobs_json(const void* v) {
  json out = json::array();
  for (const auto& b : *static_cast<const Blobs*>(v)) out.push_back(to_json(b));
  return out;
}

json text_json(const void* v) { return static_cast<const Text*>(v)->text; }
json json_json(const void* v) { return static_cast<const JsonValue*>(v)->value; }
json any_json(const void*) { return nullptr; }

const PortType kImage{"image", image_json, "cv::Mat: BGR8, mono8 or float32"};
const PortType kMask{"mask", masks_json, "list of named 8-bit masks (0/255), one per colour"};
const PortType kBlobs{"blobs", blobs_json, "list of blobs with the paper's features"};
const PortType kText{"text", text_json, "a UTF-8 string"};
const PortType kJson{"json", json_json, "a free-form JSON value"};
const PortType kAny{"any", any_json, "accepts every type"};

// Names reserved for the robot's types (DESIGN §2); their C++ values arrive with the issues that
// need them, but graphs may already name them in port declarations of plugins.
const PortType kObjects{"objects", any_json, "classified objects"};
const PortType kTrack{"track", any_json, "a tracked target"};
const PortType kHeading{"heading", any_json, "a direction (rad)"};
const PortType kDistance{"distance", any_json, "a distance (m)"};
const PortType kPtuState{"ptu_state", any_json, "PTU pan/tilt state"};
const PortType kPtuCmd{"ptu_cmd", any_json, "PTU command"};
const PortType kBasePose{"base_pose", any_json, "base pose x, y, heading"};
const PortType kTwist{"twist", any_json, "velocity command v, w"};
const PortType kScan{"scan", any_json, "laser scan"};
const PortType kGoal{"goal", any_json, "motion goal"};

}  // namespace

const PortType& PortTraits<cv::Mat>::type() { return kImage; }
const PortType& PortTraits<Masks>::type() { return kMask; }
const PortType& PortTraits<Blobs>::type() { return kBlobs; }
const PortType& PortTraits<Text>::type() { return kText; }
const PortType& PortTraits<JsonValue>::type() { return kJson; }
const PortType& PortTraits<AnyPacket>::type() { return kAny; }

const std::vector<const PortType*>& all_port_types() {
  static const std::vector<const PortType*> all{&kImage,   &kMask,     &kBlobs,   &kObjects,
                                                &kTrack,   &kHeading,  &kDistance, &kPtuState,
                                                &kPtuCmd,  &kBasePose, &kTwist,   &kScan,
                                                &kGoal,    &kText,     &kJson,    &kAny};
  return all;
}

const PortType* find_port_type(std::string_view name) {
  for (const auto* t : all_port_types())
    if (t->name == name) return t;
  return nullptr;
}

bool port_types_compatible(std::string_view from, std::string_view to) {
  return from == to || from == kAnyType || to == kAnyType;
}

json Packet::value_json() const { return body_->type->to_json(body_->data()); }

}  // namespace fovea
