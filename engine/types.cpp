#include "engine/types.hpp"

#include <cmath>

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
  json j = {{"bbox", b.bbox},   {"centroid", b.centroid}, {"size", b.size},  {"eccentricity", b.eccentricity},
            {"theta", b.theta}, {"fill", b.fill},         {"color", b.color}};
  if (b.realsize) j["realsize"] = *b.realsize;
  if (b.solidity) j["solidity"] = *b.solidity;
  if (b.notch) j["notch"] = *b.notch;
  if (b.side_cover) j["side_cover"] = *b.side_cover;
  if (b.part_of) j["part_of"] = *b.part_of;
  if (b.rejoins) j["rejoins"] = *b.rejoins;
  return j;
}

json to_json(const Object& o) {
  json j = to_json(static_cast<const Blob&>(o));
  j["type"] = o.type;
  if (o.pos3d) j["pos3d"] = *o.pos3d;
  if (o.distance) j["distance"] = *o.distance;
  if (o.pos2d) j["pos2d"] = *o.pos2d;
  if (o.id) j["id"] = *o.id;
  return j;
}

json to_json(const PtuState& s) {
  return {{"pan", s.pan},       {"tilt", s.tilt},        {"pan_speed", s.pan_speed}, {"tilt_speed", s.tilt_speed},
          {"moving", s.moving}, {"at_limit", s.at_limit}};
}

json to_json(const PtuCmd& c) {
  const char* mode = c.mode == PtuCmd::Mode::absolute   ? "absolute"
                     : c.mode == PtuCmd::Mode::relative ? "relative"
                                                        : "velocity";
  return {{"mode", mode}, {"pan", c.pan}, {"tilt", c.tilt}};
}

json to_json(const BasePose& p) { return {{"x", p.x}, {"y", p.y}, {"heading", p.heading}, {"v", p.v}, {"w", p.w}}; }

json to_json(const Twist& t) { return {{"v", t.v}, {"w", t.w}}; }

json to_json(const Scan& s) {
  json ranges = json::array();
  for (float r : s.ranges) ranges.push_back(std::isfinite(r) ? json(r) : json(nullptr));  // JSON has no inf
  return {{"angle_min", s.angle_min},
          {"angle_increment", s.angle_increment},
          {"range_min", s.range_min},
          {"range_max", s.range_max},
          {"ranges", ranges}};
}

json to_json(const Goal& g) {
  json j = g.kind == Goal::Kind::relative ? json{{"kind", "relative"}, {"heading", g.heading}, {"distance", g.distance}}
                                          : json{{"kind", "point"}, {"x", g.x}, {"y", g.y}};
  if (g.keep_distance) j["keep_distance"] = *g.keep_distance;
  if (g.max_speed) j["max_speed"] = *g.max_speed;
  return j;
}

namespace {

template <class T>
json typed_json(const void* v) {
  return to_json(*static_cast<const T*>(v));
}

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
    out.push_back({{"name", m.name},
                   {"width", m.mask.cols},
                   {"height", m.mask.rows},
                   {"pixels", m.mask.empty() ? 0 : cv::countNonZero(m.mask)}});
  }
  return out;
}

json blobs_json(const void* v) {
  json out = json::array();
  for (const auto& b : *static_cast<const Blobs*>(v)) out.push_back(to_json(b));
  return out;
}

json objects_json(const void* v) {
  json out = json::array();
  for (const auto& o : *static_cast<const Objects*>(v)) out.push_back(to_json(o));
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
const PortType kObjects{"objects", objects_json,
                        "classified objects: blob features plus type, pos3d, distance, pos2d, id"};
const PortType kTrack{"track", any_json, "a tracked target"};
const PortType kHeading{"heading", any_json, "a direction (rad)"};
const PortType kDistance{"distance", any_json, "a distance (m)"};

// The robot's state and command types (the simulated and real devices, hw/).
const PortType kPtuState{"ptu_state", typed_json<PtuState>, "PTU pan/tilt (rad) and speeds (rad/s)"};
const PortType kPtuCmd{"ptu_cmd", typed_json<PtuCmd>, "PTU command: absolute, relative or velocity"};
const PortType kBasePose{"base_pose", typed_json<BasePose>, "base pose x, y (m), heading (rad), v, w"};
const PortType kTwist{"twist", typed_json<Twist>, "velocity command v (m/s), w (rad/s)"};
const PortType kScan{"scan", typed_json<Scan>, "planar laser scan, ranges in m"};
const PortType kGoal{"goal", typed_json<Goal>,
                     "motion goal: heading (rad) + distance (m) relative to the robot, or a point x, y (m) in odom"};

}  // namespace

const PortType& PortTraits<cv::Mat>::type() { return kImage; }
const PortType& PortTraits<Masks>::type() { return kMask; }
const PortType& PortTraits<Blobs>::type() { return kBlobs; }
const PortType& PortTraits<Objects>::type() { return kObjects; }
const PortType& PortTraits<Text>::type() { return kText; }
const PortType& PortTraits<JsonValue>::type() { return kJson; }
const PortType& PortTraits<AnyPacket>::type() { return kAny; }
const PortType& PortTraits<PtuState>::type() { return kPtuState; }
const PortType& PortTraits<PtuCmd>::type() { return kPtuCmd; }
const PortType& PortTraits<BasePose>::type() { return kBasePose; }
const PortType& PortTraits<Twist>::type() { return kTwist; }
const PortType& PortTraits<Scan>::type() { return kScan; }
const PortType& PortTraits<Goal>::type() { return kGoal; }

const std::vector<const PortType*>& all_port_types() {
  static const std::vector<const PortType*> all{&kImage,    &kMask,     &kBlobs,  &kObjects,  &kTrack, &kHeading,
                                                &kDistance, &kPtuState, &kPtuCmd, &kBasePose, &kTwist, &kScan,
                                                &kGoal,     &kText,     &kJson,   &kAny};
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
