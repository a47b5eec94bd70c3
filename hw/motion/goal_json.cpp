#include "hw/motion/goal_json.hpp"

#include <cmath>
#include <stdexcept>

namespace fovea::hw {

namespace {

double number(const json& j, const char* key) {
  auto it = j.find(key);
  if (it == j.end()) throw std::invalid_argument(std::string("a goal of this kind needs \"") + key + "\"");
  if (!it->is_number() || !std::isfinite(it->get<double>()))
    throw std::invalid_argument(std::string("\"") + key + "\" must be a finite number, got " + it->dump());
  return it->get<double>();
}

}  // namespace

std::optional<Goal> goal_from_json(const json& j) {
  if (!j.is_object()) throw std::invalid_argument("a goal is a JSON object, got " + j.dump());
  if (j.empty()) return std::nullopt;
  for (const auto& [key, value] : j.items())
    if (key != "kind" && key != "heading" && key != "distance" && key != "x" && key != "y" &&
        key != "keep_distance" && key != "max_speed")
      throw std::invalid_argument("unknown goal field \"" + key +
                                  "\" (kind, heading, distance, x, y, keep_distance, max_speed)");
  auto kind = j.find("kind");
  if (kind == j.end() || !kind->is_string() || (*kind != "relative" && *kind != "point"))
    throw std::invalid_argument("\"kind\" must be \"relative\" or \"point\"");
  Goal g;
  bool relative = *kind == "relative";
  g.kind = relative ? Goal::Kind::relative : Goal::Kind::point;
  static constexpr const char* kPointFields[] = {"x", "y"};
  static constexpr const char* kRelativeFields[] = {"heading", "distance"};
  for (const char* key : relative ? kPointFields : kRelativeFields)
    if (j.contains(key))
      throw std::invalid_argument(std::string("a ") + (relative ? "relative" : "point") + " goal has no \"" + key +
                                  "\"");
  if (relative) {
    g.heading = number(j, "heading");
    g.distance = number(j, "distance");
    if (g.distance < 0) throw std::invalid_argument("\"distance\" must be >= 0 m");
  } else {
    g.x = number(j, "x");
    g.y = number(j, "y");
  }
  if (j.contains("keep_distance")) {
    g.keep_distance = number(j, "keep_distance");
    if (*g.keep_distance < 0) throw std::invalid_argument("\"keep_distance\" must be >= 0 m");
  }
  if (j.contains("max_speed")) {
    g.max_speed = number(j, "max_speed");
    if (*g.max_speed <= 0) throw std::invalid_argument("\"max_speed\" must be > 0 m/s");
  }
  return g;
}

}  // namespace fovea::hw
