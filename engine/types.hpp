#pragma once
// Named port types (DESIGN §2). Each C++ value type that travels on a port has one name, checked
// when a graph is loaded, and one JSON form used by io.jsonl_sink and golden tests (DESIGN §13).

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/mat.hpp>  // the image packet type is the one OpenCV type the engine knows

#include "engine/packet.hpp"

namespace fovea {

struct PortType {
  std::string name;
  json (*to_json)(const void* value);
  std::string doc;
};

// "any" accepts every type (sinks, gates, overlays). Edges match when names are equal or a side is any.
inline constexpr std::string_view kAnyType = "any";
bool port_types_compatible(std::string_view from, std::string_view to);

// All port type names, for validation messages and `fovea ops`.
const std::vector<const PortType*>& all_port_types();
const PortType* find_port_type(std::string_view name);

// ---- value types ------------------------------------------------------------------------------

// `mask`: a list of named 8-bit masks (0 or 255), one per requested colour.
struct NamedMask {
  std::string name;
  cv::Mat mask;
};
using Masks = std::vector<NamedMask>;

// `blobs`: connected regions with the paper's features (DESIGN §13).
struct Blob {
  std::array<int, 4> bbox{};  // x, y, w, h (the paper's boundingbox)
  std::array<double, 2> centroid{};
  double size = 0;          // pixels
  double eccentricity = 1;  // major/minor axis ratio, 1 = round
  double theta = 0;         // major-axis angle (rad)
  double fill = 1;          // bounding-box area / size, >= 1
  std::string color;
  std::optional<double> realsize;    // m², when the frame has a pose and intrinsics
  std::optional<double> solidity;    // size / convex hull area of its pixels, <= 1 (blob.extract)
  std::optional<double> notch;       // deepest notch of the outline / sqrt(size), >= 0 (blob.extract)
  std::optional<double> side_cover;  // fraction of its rows on one side a nearer object hides, 0–1 (blob.extract)
  std::optional<int> part_of;        // a part cut from the blob at this index of the same list
  std::optional<int> rejoins;        // the part at this index of the same blob with the pieces cut off its top put back
};
using Blobs = std::vector<Blob>;
json to_json(const Blob& b);

// `objects`: blobs the classifier named (classify.objects), with their place once the frame had a
// pose and the robot description was known, and an identifier once objects.database gave one.
struct Object : Blob {
  Object() = default;
  Object(Blob blob, std::string kind) : Blob(std::move(blob)), type(std::move(kind)) {}
  std::string type;                            // ball, trashcan, ... (graphs/models/objects.json)
  std::optional<std::array<double, 3>> pos3d;  // floor point under the object, world frame (m):
                                               // odometry when the frame had a base pose, else base
  std::optional<double> distance;              // depth of pos3d along the camera's optical axis (m)
  std::optional<std::array<double, 2>> pos2d;  // bearing (rad, > 0 left), range (m) in the base frame
  std::optional<std::string> id;               // "obj-7", given by objects.database
};
using Objects = std::vector<Object>;
// A blob's JSON form plus "type", and "pos3d", "distance", "pos2d" ([bearing, range]), "id" when set.
json to_json(const Object& o);

struct Text {
  std::string text;
};

// `json`: free-form structured values (object lists, reports).
struct JsonValue {
  json value;
};

// ---- robot state and commands (DESIGN §2, §13: SI units, REP 103 frames) ----

// `ptu_state`: pan and tilt (rad; pan > 0 turns left, tilt > 0 looks up) and their speeds (rad/s).
struct PtuState {
  double pan = 0, tilt = 0;
  double pan_speed = 0, tilt_speed = 0;
  bool moving = false;
  bool at_limit = false;  // the last command asked for a position beyond a limit
};
json to_json(const PtuState& s);

// `ptu_cmd`: a target position (absolute, or relative to the last target) or a speed per axis.
struct PtuCmd {
  enum class Mode { absolute, relative, velocity };
  Mode mode = Mode::absolute;
  double pan = 0, tilt = 0;  // rad, or rad/s for velocity
};
json to_json(const PtuCmd& c);

// `base_pose`: the base frame on the floor in the odometry frame (m, rad) and its speeds.
struct BasePose {
  double x = 0, y = 0, heading = 0;
  double v = 0, w = 0;  // m/s forward, rad/s counter-clockwise
};
json to_json(const BasePose& p);

// `twist`: a velocity command for a differential-drive base.
struct Twist {
  double v = 0, w = 0;
};
json to_json(const Twist& t);

// `scan`: one planar laser sweep, counter-clockwise from angle_min (rad, in the laser frame);
// a beam that hits nothing within range_max reads +infinity.
struct Scan {
  double angle_min = 0, angle_increment = 0;
  double range_min = 0, range_max = 0;
  std::vector<float> ranges;
};
json to_json(const Scan& s);

// `goal`: where motion.control drives the base (docs/motion-control.md). `relative`: a direction
// (rad, > 0 left of the robot's heading) and a distance (m), both from the robot's pose at the
// packet's capture (its wave's base pose; else the odometry when motion control first reads it);
// `point`: x, y in the odometry frame (m). keep_distance stops that far short of the goal (person
// following: keep a set distance); max_speed caps the forward speed (m/s). Absent: the node's own.
struct Goal {
  enum class Kind { relative, point };
  Kind kind = Kind::relative;
  double heading = 0, distance = 0;  // relative
  double x = 0, y = 0;               // point
  std::optional<double> keep_distance, max_speed;
};
// {"kind": "relative", "heading", "distance"} or {"kind": "point", "x", "y"}, plus
// "keep_distance" and "max_speed" when set.
json to_json(const Goal& g);

// A handle to "any packet": used by nodes whose ports accept every type.
struct AnyPacket {};

#define FOVEA_PORT_TRAITS(T)       \
  template <>                      \
  struct PortTraits<T> {           \
    static const PortType& type(); \
  };
FOVEA_PORT_TRAITS(cv::Mat)
FOVEA_PORT_TRAITS(Masks)
FOVEA_PORT_TRAITS(Blobs)
FOVEA_PORT_TRAITS(Objects)
FOVEA_PORT_TRAITS(Text)
FOVEA_PORT_TRAITS(JsonValue)
FOVEA_PORT_TRAITS(AnyPacket)
FOVEA_PORT_TRAITS(PtuState)
FOVEA_PORT_TRAITS(PtuCmd)
FOVEA_PORT_TRAITS(BasePose)
FOVEA_PORT_TRAITS(Twist)
FOVEA_PORT_TRAITS(Scan)
FOVEA_PORT_TRAITS(Goal)
#undef FOVEA_PORT_TRAITS

}  // namespace fovea
