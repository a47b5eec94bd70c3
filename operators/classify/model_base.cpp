#include "operators/classify/model_base.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/node.hpp"
#include "robot/json_reader.hpp"

namespace fovea {

const std::vector<std::pair<const char*, Feature>>& feature_names() {
  static const std::vector<std::pair<const char*, Feature>> names{
      {"size", Feature::size},     {"realsize", Feature::realsize},    {"eccentricity", Feature::eccentricity},
      {"fill", Feature::fill},     {"theta", Feature::theta},          {"width", Feature::width},
      {"height", Feature::height}, {"aspect", Feature::aspect},        {"solidity", Feature::solidity},
      {"notch", Feature::notch},   {"side_cover", Feature::side_cover}};
  return names;
}

const char* to_string(Feature f) {
  for (const auto& [name, feature] : feature_names())
    if (feature == f) return name;
  return "?";
}

std::optional<double> feature_value(const Blob& b, Feature f) {
  switch (f) {
    case Feature::size: return b.size;
    case Feature::realsize: return b.realsize;
    case Feature::eccentricity: return b.eccentricity;
    case Feature::fill: return b.fill;
    case Feature::theta: return b.theta;
    case Feature::width: return b.bbox[2];
    case Feature::height: return b.bbox[3];
    case Feature::aspect:
      if (b.bbox[2] <= 0) return std::nullopt;
      return static_cast<double>(b.bbox[3]) / b.bbox[2];
    case Feature::solidity: return b.solidity;
    case Feature::notch: return b.notch;
    case Feature::side_cover: return b.side_cover;
  }
  return std::nullopt;
}

Interval BoundsTable::at(double tilt) const {
  if (tilt <= rows.front().tilt) return rows.front().bounds;
  if (tilt >= rows.back().tilt) return rows.back().bounds;
  auto hi = std::upper_bound(rows.begin(), rows.end(), tilt, [](double t, const Row& r) { return t < r.tilt; });
  auto lo = hi - 1;
  const double a = (tilt - lo->tilt) / (hi->tilt - lo->tilt);
  return {std::lerp(lo->bounds.min, hi->bounds.min, a), std::lerp(lo->bounds.max, hi->bounds.max, a)};
}

bool ObjectModel::has_color(const std::string& color) const {
  return std::find(colors.begin(), colors.end(), kNoColor) != colors.end() ||
         std::find(colors.begin(), colors.end(), color) != colors.end();
}

bool ObjectModel::fits(const Blob& blob, double tilt) const {
  for (const auto& [feature, table] : features) {
    std::optional<double> v = feature_value(blob, feature);
    if (!v || !std::isfinite(*v)) return false;  // restrictive: a feature it cannot check fails
    const Interval b = table.at(tilt);
    if (feature == Feature::theta) {
      // Fold the axis angle into [min, min + π): the same axis in any of its two directions.
      const double folded =
          b.min + std::fmod(std::fmod(*v - b.min, std::numbers::pi) + std::numbers::pi, std::numbers::pi);
      if (folded > b.max) return false;
    } else if (*v < b.min || *v > b.max) {
      return false;
    }
  }
  return true;
}

const ObjectModel* ModelBase::find(std::string_view type) const {
  auto it = models.find(type);
  return it == models.end() ? nullptr : &it->second;
}

bool ModelBase::knows_color(std::string_view color) const {
  return color == kNoColor || std::find(colors.begin(), colors.end(), color) != colors.end();
}

namespace {

// The names of feature_names(), for the reader's unknown-key check.
const std::vector<const char*>& feature_keys() {
  static const std::vector<const char*> keys = [] {
    std::vector<const char*> k;
    for (const auto& [name, feature] : feature_names()) k.push_back(name);
    return k;
  }();
  return keys;
}

std::string known_list(const ModelBase& base) {
  std::string s;
  for (const auto& [name, m] : base.models) s += (s.empty() ? "" : ", ") + name;
  return s;
}

BoundsTable read_table(const JsonReader& r, const json& rows, const std::string& ptr) {
  BoundsTable t;
  if (!rows.is_array() || rows.empty()) {
    r.error(ptr, "must be a non-empty array of {\"tilt\", \"min\", \"max\"} rows");
    return t;
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::string rp = ptr + "/" + std::to_string(i);
    if (!r.object(rows[i], rp, {"tilt", "min", "max"})) continue;
    BoundsTable::Row row{r.number(rows[i], rp, "tilt", {}, -std::numbers::pi / 2, std::numbers::pi / 2),
                         {r.number(rows[i], rp, "min", {}), r.number(rows[i], rp, "max", {})}};
    if (row.bounds.min > row.bounds.max)
      r.error(rp + "/min", "min " + std::to_string(row.bounds.min) + " is above max " + std::to_string(row.bounds.max));
    if (!t.rows.empty() && row.tilt <= t.rows.back().tilt)
      r.error(rp + "/tilt", "tilts must increase strictly down the table (" + std::to_string(row.tilt) + " after " +
                                std::to_string(t.rows.back().tilt) + ")");
    t.rows.push_back(row);
  }
  return t;
}

void read_model(const JsonReader& r, const json& j, const std::string& ptr, ModelBase& base, ObjectModel& m) {
  if (!r.object(j, ptr, {"doc", "colors", "radius", "features"})) return;
  if (j.contains("radius")) m.radius = r.number(j, ptr, "radius", {}, 0.01, 10);
  if (const json* colors = r.field(j, ptr, "colors", false)) {
    if (!colors->is_array() || colors->empty()) r.error(ptr + "/colors", "must be a non-empty array of colour names");
    else
      for (size_t i = 0; i < colors->size(); ++i) {
        const json& c = (*colors)[i];
        if (!c.is_string() || !base.knows_color(c.get<std::string>()))
          r.error(ptr + "/colors/" + std::to_string(i), "is not a colour of /colors (or \"nocolor\")");
        else m.colors.push_back(c.get<std::string>());
      }
  }
  const json* features = r.field(j, ptr, "features", false);
  if (!features) return;
  const std::string fp = ptr + "/features";
  if (!r.object(*features, fp, feature_keys())) return;
  if (features->empty()) r.error(fp, "a model must bound at least one feature (colour alone never decides)");
  for (const auto& [name, feature] : feature_names())
    if (auto it = features->find(name); it != features->end())
      m.features[feature] = read_table(r, *it, fp + "/" + name);
}

}  // namespace

Diagnostics read_model_base(const json& doc, const std::string& file, ModelBase& out) {
  Diagnostics errors;
  JsonReader r(file, errors);
  out = ModelBase{};
  out.file = file;
  if (!r.object(doc, "", {"fovea_objects", "doc", "colors", "types"})) return errors;
  r.integer(doc, "", "fovea_objects", {}, 1, 1);
  if (const json* colors = r.field(doc, "", "colors", false)) {
    if (!colors->is_array() || colors->empty()) r.error("/colors", "must be a non-empty array of colour names");
    else
      for (size_t i = 0; i < colors->size(); ++i) {
        const json& c = (*colors)[i];
        if (!c.is_string() || c == kNoColor) r.error("/colors/" + std::to_string(i), "must be a colour name");
        else out.colors.push_back(c.get<std::string>());
      }
  }
  const json* types = r.field(doc, "", "types", false);
  if (!types) return errors;
  if (!types->is_object() || types->empty()) {
    r.error("/types", "must be an object of object models keyed by type");
    return errors;
  }
  for (const auto& [name, model] : types->items()) {
    const std::string ptr = "/types/" + pointer_escape(name);
    if (name == kNoType) {
      r.error(ptr, "\"notype\" is the wildcard of object lists, not a type");
      continue;
    }
    ObjectModel m;
    m.type = name;
    read_model(r, model, ptr, out, m);
    out.models.emplace(name, std::move(m));
  }
  return errors;
}

Diagnostics load_model_base(const std::filesystem::path& file, ModelBase& out) {
  Diagnostics errors;
  json doc;
  if (!JsonReader::parse_file(file, doc, errors)) return errors;
  return read_model_base(doc, file.string(), out);
}

ModelBase load_model_base_or_throw(const std::filesystem::path& file) {
  ModelBase base;
  if (Diagnostics d = load_model_base(file, base); !d.empty()) {
    std::string msg = "model base " + file.string() + " has errors:";
    for (const auto& e : d) msg += "\n  " + format(e);
    throw ConfigError(msg);
  }
  return base;
}

std::vector<ObjectRequest> read_object_list(const json& list, const ModelBase& base, const std::string& pointer,
                                            Diagnostics& errors) {
  std::vector<ObjectRequest> out;
  JsonReader r("", errors);
  if (!list.is_array()) {
    r.error(pointer, "must be an array of {\"type\", \"color\"} (an object list)");
    return out;
  }
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string ptr = pointer + "/" + std::to_string(i);
    if (!r.object(list[i], ptr, {"type", "color"})) continue;
    ObjectRequest q{r.string(list[i], ptr, "type", std::string(kNoType)),
                    r.string(list[i], ptr, "color", std::string(kNoColor))};
    if (q.type != kNoType && !base.find(q.type))
      r.error(ptr + "/type",
              "\"" + q.type + "\" is not a type of " + base.file + " (" + known_list(base) + ", or notype)");
    else if (!base.knows_color(q.color)) r.error(ptr + "/color", "\"" + q.color + "\" is not a colour of " + base.file);
    else if (q.type != kNoType && q.color != kNoColor && !base.find(q.type)->has_color(q.color))
      r.error(ptr + "/color", "a " + q.type + " is never " + q.color + " in " + base.file);
    else out.push_back(q);
  }
  return out;
}

}  // namespace fovea
