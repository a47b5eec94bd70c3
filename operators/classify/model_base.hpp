#pragma once
// The object model base (paper §3.2; format in docs/object-models.md): per object type the colours
// it can have and, per shape feature it uses, lower and upper bounds tabulated over the camera's
// tilt angle. Objects rest on a flat floor, so the tilt stands for the distance; bounds between two
// table rows are interpolated linearly, outside the table they are those of the nearest row.
//
// Loading is strict (robot/json_reader.hpp): an unknown key, a bound with min > max, a tilt table
// out of order or a colour the base does not know is an error naming the file and JSON pointer.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/diagnostic.hpp"
#include "engine/types.hpp"

namespace fovea {

// Wildcards of object lists: any type, any colour.
inline constexpr const char* kNoType = "notype";
inline constexpr const char* kNoColor = "nocolor";

// The shape features a model may bound (DESIGN §13 names; width, height and aspect from the bbox;
// solidity, notch and side_cover from blob.extract, beyond the paper).
enum class Feature { size, realsize, eccentricity, fill, theta, width, height, aspect, solidity, notch, side_cover };
const std::vector<std::pair<const char*, Feature>>& feature_names();
const char* to_string(Feature f);
// The feature's value for a blob; nullopt when the blob lacks it (realsize without a pose).
std::optional<double> feature_value(const Blob& blob, Feature f);

struct Interval {
  double min = 0, max = 0;
};

// Bounds of one feature over tilt (rows sorted by strictly increasing tilt, rad).
struct BoundsTable {
  struct Row {
    double tilt;
    Interval bounds;
  };
  std::vector<Row> rows;
  Interval at(double tilt) const;  // linear between rows, clamped outside
};

struct ObjectModel {
  std::string type;
  std::vector<std::string> colors;  // colours this type comes in; {"nocolor"} = any
  std::optional<double> radius;     // objects.database: an observation this close is the same object (m)
  std::map<Feature, BoundsTable> features;
  bool has_color(const std::string& color) const;
  // Every feature inside its bounds at this tilt (theta modulo π: an axis has no direction).
  bool fits(const Blob& blob, double tilt) const;
};

struct ModelBase {
  std::string file;
  std::vector<std::string> colors;  // the colour names the base knows (the colour table's)
  std::map<std::string, ObjectModel, std::less<>> models;
  const ObjectModel* find(std::string_view type) const;
  bool knows_color(std::string_view color) const;
};

// Loads a model base; every problem goes to `errors` (file + JSON pointer).
Diagnostics load_model_base(const std::filesystem::path& file, ModelBase& out);
// The same from an already parsed document (`file` names it in messages).
Diagnostics read_model_base(const json& doc, const std::string& file, ModelBase& out);
// Loads or throws ConfigError listing every problem (for configure()).
ModelBase load_model_base_or_throw(const std::filesystem::path& file);

// One entry of an object list: {"type": "ball", "color": "red"}, either may be a wildcard.
struct ObjectRequest {
  std::string type = kNoType;
  std::string color = kNoColor;
  bool matches(const std::string& t, const std::string& c) const {
    return (type == kNoType || type == t) && (color == kNoColor || color == c);
  }
};
// Reads an object list against the base; problems name `pointer` + "/i/type" etc.
std::vector<ObjectRequest> read_object_list(const json& list, const ModelBase& base, const std::string& pointer,
                                            Diagnostics& errors);

}  // namespace fovea
