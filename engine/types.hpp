#pragma once
// Named port types (DESIGN §2). Each C++ value type that travels on a port has one name, checked
// when a graph is loaded, and one JSON form used by io.jsonl_sink and golden tests (DESIGN §13).

#include <array>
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
  std::array<int, 4> bbox{};        // x, y, w, h (the paper's boundingbox)
  std::array<double, 2> centroid{};
  double size = 0;                  // pixels
  double eccentricity = 1;          // major/minor axis ratio, 1 = round
  double theta = 0;                 // major-axis angle (rad)
  double fill = 1;                  // bounding-box area / size, >= 1
  std::string color;
  std::optional<double> realsize;   // m², when the frame has a pose and intrinsics
};
using Blobs = std::vector<Blob>;
json to_json(const Blob& b);

struct Text {
  std::string text;
};

// `json`: free-form structured values (object lists, reports).
struct JsonValue {
  json value;
};

// A handle to "any packet": used by nodes whose ports accept every type.
struct AnyPacket {};

#define FOVEA_PORT_TRAITS(T)                   \
  template <>                                  \
  struct PortTraits<T> {                       \
    static const PortType& type();             \
  };
FOVEA_PORT_TRAITS(cv::Mat)
FOVEA_PORT_TRAITS(Masks)
FOVEA_PORT_TRAITS(Blobs)
FOVEA_PORT_TRAITS(Text)
FOVEA_PORT_TRAITS(JsonValue)
FOVEA_PORT_TRAITS(AnyPacket)
#undef FOVEA_PORT_TRAITS

}  // namespace fovea
