#include "operators/color/color_table.hpp"

#include <sstream>
#include <type_traits>

#include "engine/packet.hpp"
#include "robot/json_reader.hpp"

namespace fovea {

const ColorRule* ColorTable::find(const std::string& name) const {
  for (const auto& c : colors)
    if (c.name == name) return &c;
  return nullptr;
}

std::string ColorTable::names() const {
  std::string s;
  for (const auto& c : colors) s += (s.empty() ? "" : ", ") + c.name;
  return s;
}

namespace {

// A closed interval [lo, hi] inside [min, max]; reports wrong type, range and lo > hi.
template <class T>
std::array<T, 2> interval(const JsonReader& r, const json& obj, const std::string& ptr, const char* key,
                          std::array<T, 2> def, T min, T max, bool required) {
  const json* v = r.field(obj, ptr, key, !required);
  if (!v) return def;
  const std::string at = ptr + "/" + key;
  constexpr bool integral = std::is_integral_v<T>;
  if (!v->is_array() || v->size() != 2) {
    r.error(at, std::string("must be an interval [lo, hi] of ") + (integral ? "integers" : "numbers"));
    return def;
  }
  std::array<T, 2> out = def;
  bool ok = true;
  for (size_t i = 0; i < 2; ++i) {
    const json& e = (*v)[i];
    if (integral ? !e.is_number_integer() : !e.is_number()) {
      r.error(at + "/" + std::to_string(i), integral ? "must be an integer" : "must be a number");
      ok = false;
      continue;
    }
    double d = e.get<double>();
    if (d < static_cast<double>(min) || d > static_cast<double>(max)) {
      std::ostringstream msg;
      msg << d << " is out of range [" << min << ", " << max << "]";
      r.error(at + "/" + std::to_string(i), msg.str());
      ok = false;
      continue;
    }
    out[i] = e.get<T>();
  }
  if (ok && out[0] > out[1]) {
    std::ostringstream msg;
    msg << "lower bound " << out[0] << " is above upper bound " << out[1];
    r.error(at, msg.str());
  }
  return out;
}

ColorRule read_rule(const JsonReader& r, const std::string& name, const json& c, const std::string& ptr) {
  ColorRule rule;
  rule.name = name;
  if (!r.object(c, ptr, {"ncc", "rgb", "intensity", "doc"})) return rule;
  if (c.contains("doc") && !c.at("doc").is_string()) r.error(ptr + "/doc", "must be a string");
  const bool ncc = c.contains("ncc"), rgb = c.contains("rgb");
  if (ncc == rgb) {
    r.error(ptr, "needs exactly one of \"ncc\" (an r-g rectangle) or \"rgb\" (channel bounds)");
    return rule;
  }
  if (ncc) {
    const std::string p = ptr + "/ncc";
    const json& n = c.at("ncc");
    if (r.object(n, p, {"r", "g"})) {
      rule.r = interval<double>(r, n, p, "r", {0, 1}, 0, 1, true);
      rule.g = interval<double>(r, n, p, "g", {0, 1}, 0, 1, true);
    }
    rule.intensity = interval<int>(r, c, ptr, "intensity", {1, 765}, 0, 765, false);
  } else {
    rule.space = ColorRule::Space::rgb;
    const std::string p = ptr + "/rgb";
    const json& n = c.at("rgb");
    if (r.object(n, p, {"r", "g", "b"})) {
      rule.red = interval<int>(r, n, p, "r", {0, 255}, 0, 255, true);
      rule.green = interval<int>(r, n, p, "g", {0, 255}, 0, 255, true);
      rule.blue = interval<int>(r, n, p, "b", {0, 255}, 0, 255, true);
    }
    rule.intensity = interval<int>(r, c, ptr, "intensity", {0, 765}, 0, 765, false);
  }
  return rule;
}

}  // namespace

Diagnostics load_color_table(const std::filesystem::path& file, ColorTable& out) {
  Diagnostics errors;
  out = ColorTable{};
  out.file = file.string();
  json doc;
  if (!JsonReader::parse_file(file, doc, errors)) return errors;
  JsonReader r(out.file, errors);
  if (!r.object(doc, "", {"version", "doc", "colors"})) return errors;
  out.version = r.integer(doc, "", "version", std::nullopt, 1, 1);
  out.doc = r.string(doc, "", "doc", "");
  const json* colors = r.field(doc, "", "colors", false);
  if (!colors) return errors;
  if (!colors->is_object() || colors->empty()) {
    r.error("/colors", "must be an object with at least one colour");
    return errors;
  }
  for (const auto& [name, c] : colors->items()) {
    const std::string ptr = "/colors/" + pointer_escape(name);
    if (name == kNoColor) {
      r.error(ptr, "\"nocolor\" is reserved: it stands for every colour of the table");
      continue;
    }
    out.colors.push_back(read_rule(r, name, c, ptr));
  }
  return errors;
}

std::vector<ColorRule> select_colors(const ColorTable& table, const std::vector<std::string>& names,
                                     const std::string& pointer, Diagnostics& errors) {
  std::vector<ColorRule> out;
  for (size_t i = 0; i < names.size(); ++i) {
    auto add = [&out](const ColorRule& c) {  // a colour asked for twice gives one mask
      for (const auto& o : out)
        if (o.name == c.name) return;
      out.push_back(c);
    };
    if (names[i] == kNoColor) {
      for (const auto& c : table.colors) add(c);
    } else if (const ColorRule* c = table.find(names[i])) {
      add(*c);
    } else {
      errors.push_back({"", pointer + "/" + std::to_string(i),
                        "\"" + names[i] + "\" is not a colour of " + table.file + " (known: " + table.names() +
                            ", nocolor)"});
    }
  }
  return out;
}

}  // namespace fovea
