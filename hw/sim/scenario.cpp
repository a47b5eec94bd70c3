#include "hw/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/graph.hpp"
#include "robot/json_reader.hpp"

namespace fovea::sim {

using fovea::JsonReader;

std::optional<Color> named_color(const std::string& name) {
  // sRGB-ish values divided by 255, stored B, G, R.
  static const std::map<std::string, std::array<int, 3>, std::less<>> kColors{
      {"red", {210, 30, 30}},         {"green", {40, 170, 60}},   {"blue", {35, 70, 200}},
      {"yellow", {235, 210, 40}},     {"orange", {240, 130, 30}}, {"white", {235, 235, 235}},
      {"black", {25, 25, 25}},        {"grey", {128, 128, 128}},  {"gray", {128, 128, 128}},
      {"lightgrey", {190, 190, 190}}, {"darkgrey", {70, 70, 70}}, {"brown", {120, 80, 45}},
      {"beige", {220, 210, 185}},     {"cyan", {40, 190, 200}},   {"magenta", {200, 40, 170}},
      {"pink", {240, 150, 170}},      {"purple", {120, 50, 160}}, {"wood", {170, 125, 75}},
      {"skin", {225, 180, 150}},      {"navy", {30, 40, 110}},    {"lightblue", {110, 150, 220}},
      {"darkblue", {25, 45, 140}}};
  auto it = kColors.find(name);
  if (it == kColors.end()) return std::nullopt;
  return Color(it->second[2] / 255.0, it->second[1] / 255.0, it->second[0] / 255.0);
}

namespace {

class ScenarioReader {
 public:
  ScenarioReader(JsonReader& r, std::filesystem::path base_dir) : r_(r), dir_(std::move(base_dir)) {}

  Color color(const json& obj, const std::string& ptr, const char* key, const std::string& def,
              std::string* name_out = nullptr) const {
    const json* v = r_.field(obj, ptr, key, true);
    if (!v) {
      if (name_out) *name_out = def;
      return *named_color(def);
    }
    return color_value(*v, ptr + "/" + key, name_out);
  }

  Color color_value(const json& v, const std::string& ptr, std::string* name_out = nullptr) const {
    if (v.is_string()) {
      if (auto c = named_color(v.get<std::string>())) {
        if (name_out) *name_out = v.get<std::string>();
        return *c;
      }
      r_.error(ptr, "\"" + v.get<std::string>() +
                        "\" is not a colour name (red, green, blue, yellow, orange, white, "
                        "black, grey, brown, beige, cyan, magenta, pink, purple, wood, navy, ...)");
    } else if (v.is_array() && v.size() == 3 && std::all_of(v.begin(), v.end(), [](const json& c) {
                 return c.is_number() && c.get<double>() >= 0 && c.get<double>() <= 255;
               })) {
      if (name_out) *name_out = "custom";
      return Color(v[2].get<double>() / 255, v[1].get<double>() / 255, v[0].get<double>() / 255);
    } else {
      r_.error(ptr, "must be a colour name or [r, g, b] with values 0 to 255");
    }
    return Color(0.5, 0.5, 0.5);
  }

  Vec2 vec2(const json& obj, const std::string& ptr, const char* key, std::optional<Vec2> def = {}) const {
    auto a =
        r_.numbers<2>(obj, ptr, key, def ? std::optional(std::array<double, 2>{def->x(), def->y()}) : std::nullopt);
    return {a[0], a[1]};
  }

  template <class F>
  void each(const json& obj, const std::string& ptr, const char* key, F&& f) const {
    const json* v = r_.field(obj, ptr, key, true);
    if (!v) return;
    if (!v->is_array()) {
      r_.error(ptr + "/" + key, "must be an array");
      return;
    }
    for (size_t i = 0; i < v->size(); ++i) f((*v)[i], ptr + "/" + key + "/" + std::to_string(i));
  }

  void robot(const json& j, Scenario& s, Diagnostics& errors) const {
    const std::string p = "/robot";
    if (!r_.object(j, p, {"description", "start", "ptu", "drive", "gaze"})) return;
    std::string desc = r_.string(j, p, "description", {});
    if (!desc.empty()) {
      auto path = dir_ / desc;
      for (auto& e : fovea::load_robot_description(path, s.robot)) {
        if (e.file.empty()) e.file = path.string();
        errors.push_back(e);
      }
    }
    if (const json* st = r_.field(j, p, "start", true); st && r_.object(*st, p + "/start", {"x", "y", "heading"})) {
      s.start.x = r_.number(*st, p + "/start", "x", 0.0);
      s.start.y = r_.number(*st, p + "/start", "y", 0.0);
      s.start.heading = r_.number(*st, p + "/start", "heading", 0.0, -7, 7);
    }
    if (const json* pt = r_.field(j, p, "ptu", true); pt && r_.object(*pt, p + "/ptu", {"pan", "tilt"})) {
      s.start_pan = r_.number(*pt, p + "/ptu", "pan", 0.0, -3.2, 3.2);
      s.start_tilt = r_.number(*pt, p + "/ptu", "tilt", 0.0, -3.2, 3.2);
    }
    each(j, p, "drive", [&](const json& d, const std::string& dp) {
      if (!r_.object(d, dp, {"at", "v", "w"})) return;
      s.drive.push_back(
          {r_.number(d, dp, "at", {}, 0), {r_.number(d, dp, "v", 0.0, -5, 5), r_.number(d, dp, "w", 0.0, -10, 10)}});
    });
    each(j, p, "gaze", [&](const json& g, const std::string& gp) {
      if (!r_.object(g, gp, {"at", "mode", "pan", "tilt"})) return;
      GazeCommand c;
      c.at = r_.number(g, gp, "at", {}, 0);
      std::string mode = r_.string(g, gp, "mode", "absolute");
      if (mode == "relative") c.cmd.mode = PtuCmd::Mode::relative;
      else if (mode == "velocity") c.cmd.mode = PtuCmd::Mode::velocity;
      else if (mode != "absolute")
        r_.error(gp + "/mode", "\"" + mode + "\" is not one of absolute, relative, velocity");
      c.cmd.pan = r_.number(g, gp, "pan", 0.0, -10, 10);
      c.cmd.tilt = r_.number(g, gp, "tilt", 0.0, -10, 10);
      s.gaze.push_back(c);
    });
    auto by_time = [](const auto& a, const auto& b) { return a.at < b.at; };
    std::stable_sort(s.drive.begin(), s.drive.end(), by_time);
    std::stable_sort(s.gaze.begin(), s.gaze.end(), by_time);
  }

  void object(const json& o, const std::string& op, Scenario& s) const {
    if (!r_.object(o, op, {"name", "type", "color", "pos", "z", "yaw", "diameter", "height", "size", "emissive"}))
      return;
    Object ob;
    ob.name = r_.string(o, op, "name", "object" + std::to_string(s.objects.size()));
    ob.type = r_.string(o, op, "type", {});
    static const std::map<std::string, std::array<double, 3>, std::less<>> kDefaults{
        {"ball", {0.2, 0.2, 0.2}},     {"cylinder", {0.25, 0.25, 0.5}}, {"trashcan", {0.35, 0.35, 0.6}},
        {"bottle", {0.08, 0.08, 0.3}}, {"block", {0.3, 0.3, 0.3}},      {"palette", {1.2, 0.8, 0.15}},
        {"table", {1.4, 0.8, 0.75}}};
    auto def = kDefaults.find(ob.type);
    if (def == kDefaults.end()) {
      r_.error(op + "/type",
               "\"" + ob.type + "\" is not one of ball, cylinder, trashcan, bottle, block, palette, table");
      return;
    }
    ob.color = color(o, op, "color", ob.type == "palette" || ob.type == "table" ? "wood" : "grey", &ob.color_name);
    ob.pos = vec2(o, op, "pos");
    ob.z = r_.number(o, op, "z", 0.0, 0, 10);
    ob.yaw = r_.number(o, op, "yaw", 0.0, -7, 7);
    ob.emissive = r_.boolean(o, op, "emissive", false);
    auto d = def->second;
    bool round = ob.type == "ball" || ob.type == "cylinder" || ob.type == "trashcan" || ob.type == "bottle";
    if (round) {
      double dia = r_.number(o, op, "diameter", d[0], 0.005, 10);
      double h = ob.type == "ball" ? dia : r_.number(o, op, "height", d[2], 0.005, 10);
      if (ob.type == "ball" && o.contains("height")) r_.error(op + "/height", "a ball has a diameter only");
      if (o.contains("size")) r_.error(op + "/size", "a " + ob.type + " has a diameter and a height, not a size");
      ob.size = Vec3(dia, dia, h);
    } else {
      auto sz = r_.numbers<3>(o, op, "size", d);
      if (o.contains("diameter")) r_.error(op + "/diameter", "a " + ob.type + " has a size [length, width, height]");
      for (int i = 0; i < 3; ++i)
        if (sz[static_cast<size_t>(i)] <= 0) r_.error(op + "/size/" + std::to_string(i), "must be positive");
      ob.size = Vec3(sz[0], sz[1], sz[2]);
    }
    s.objects.push_back(ob);
  }

  void person(const json& o, const std::string& pp, Scenario& s) const {
    if (!r_.object(o, pp, {"name", "shirt", "trousers", "skin", "height", "speed", "enter", "exit", "loop", "path"}))
      return;
    Person p;
    p.name = r_.string(o, pp, "name", "person" + std::to_string(s.persons.size()));
    if (const json* sh = r_.field(o, pp, "shirt", false)) {
      if (sh->is_array() && (sh->size() == 1 || sh->size() == 2) && !(*sh)[0].is_number()) {
        for (size_t i = 0; i < sh->size(); ++i) {
          std::string name;
          p.shirt.push_back(color_value((*sh)[i], pp + "/shirt/" + std::to_string(i), &name));
          p.shirt_names.push_back(name);
        }
      } else {
        std::string name;
        p.shirt.push_back(color_value(*sh, pp + "/shirt", &name));
        p.shirt_names.push_back(name);
      }
    }
    if (p.shirt.empty()) p.shirt.push_back(Color(0.5, 0.5, 0.5));
    p.trousers = color(o, pp, "trousers", "navy");
    p.skin = color(o, pp, "skin", "skin");
    p.height = r_.number(o, pp, "height", 1.75, 0.5, 2.5);
    p.speed = r_.number(o, pp, "speed", 1.0, 0, 5);
    p.enter = r_.number(o, pp, "enter", 0.0, 0);
    p.exit = r_.boolean(o, pp, "exit", false);
    p.loop = r_.boolean(o, pp, "loop", false);
    each(o, pp, "path", [&](const json& w, const std::string& wp) {
      if (!w.is_array() || w.size() != 2 || !w[0].is_number() || !w[1].is_number()) {
        r_.error(wp, "a waypoint is [x, y]");
        return;
      }
      p.path.emplace_back(w[0].get<double>(), w[1].get<double>());
    });
    if (p.path.empty()) r_.error(pp + "/path", "needs at least one waypoint [x, y]");
    s.persons.push_back(p);
  }

  void world(const json& w, Scenario& s) const {
    const std::string p = "/world";
    if (!r_.object(w, p,
                   {"ambient", "floor", "ceiling", "ceiling_height", "wall", "rooms", "walls", "doors", "lights",
                    "objects", "persons"}))
      return;
    s.ambient = r_.number(w, p, "ambient", 0.35, 0, 2);
    s.floor_color = color(w, p, "floor", "lightgrey");
    s.ceiling_color = color(w, p, "ceiling", "white");
    s.ceiling_height = r_.number(w, p, "ceiling_height", 2.5, 0.5, 20);
    Wall proto{{0, 0}, {0, 0}, s.ceiling_height, 0.1, *named_color("beige")};
    if (const json* wd = r_.field(w, p, "wall", true);
        wd && r_.object(*wd, p + "/wall", {"height", "thickness", "color"})) {
      proto.height = r_.number(*wd, p + "/wall", "height", s.ceiling_height, 0.1, 20);
      proto.thickness = r_.number(*wd, p + "/wall", "thickness", 0.1, 0.01, 2);
      proto.color = color(*wd, p + "/wall", "color", "beige");
    }
    each(w, p, "rooms", [&](const json& o, const std::string& rp) {
      if (!r_.object(o, rp, {"name", "min", "max", "floor", "walls"})) return;
      Room room{r_.string(o, rp, "name", "room" + std::to_string(s.rooms.size())), vec2(o, rp, "min"),
                vec2(o, rp, "max"), color(o, rp, "floor", "lightgrey")};
      if (room.min.x() >= room.max.x() || room.min.y() >= room.max.y())
        r_.error(rp, "min must be below max in x and y");
      s.rooms.push_back(room);
      if (!r_.boolean(o, rp, "walls", true)) return;  // a floor area (a stock area in a hall)
      Vec2 c[4] = {room.min, {room.max.x(), room.min.y()}, room.max, {room.min.x(), room.max.y()}};
      for (int i = 0; i < 4; ++i) {
        Wall wall = proto;
        wall.a = c[i];
        wall.b = c[(i + 1) % 4];
        s.walls.push_back(wall);
      }
    });
    each(w, p, "walls", [&](const json& o, const std::string& wp) {
      if (!r_.object(o, wp, {"from", "to", "height", "thickness", "color"})) return;
      Wall wall = proto;
      wall.a = vec2(o, wp, "from");
      wall.b = vec2(o, wp, "to");
      wall.height = r_.number(o, wp, "height", proto.height, 0.01, 20);
      wall.thickness = r_.number(o, wp, "thickness", proto.thickness, 0.01, 2);
      if (o.contains("color")) wall.color = color(o, wp, "color", "beige");
      if ((wall.b - wall.a).norm() < 1e-6) r_.error(wp, "a wall needs two different end points");
      s.walls.push_back(wall);
    });
    each(w, p, "doors", [&](const json& o, const std::string& dp) {
      if (!r_.object(o, dp, {"at", "width"})) return;
      s.doors.push_back({vec2(o, dp, "at"), r_.number(o, dp, "width", 0.9, 0.1, 10)});
    });
    each(w, p, "lights", [&](const json& o, const std::string& lp) {
      if (!r_.object(o, lp, {"name", "type", "pos", "normal", "width", "height", "intensity", "range"})) return;
      Light l;
      l.name = r_.string(o, lp, "name", "light" + std::to_string(s.lights.size()));
      std::string type = r_.string(o, lp, "type", "lamp");
      if (type == "window") l.kind = Light::Kind::window;
      else if (type != "lamp") r_.error(lp + "/type", "\"" + type + "\" is not one of lamp, window");
      auto pos = r_.numbers<3>(o, lp, "pos", {});
      l.pos = Vec3(pos[0], pos[1], pos[2]);
      l.normal = vec2(o, lp, "normal", Vec2(1, 0));
      if (l.normal.norm() < 1e-9) r_.error(lp + "/normal", "must not be zero");
      else l.normal.normalize();
      l.width = r_.number(o, lp, "width", 1.2, 0.05, 20);
      l.height = r_.number(o, lp, "height", 1.0, 0.05, 20);
      l.intensity = r_.number(o, lp, "intensity", 1.0, 0, 20);
      l.range = r_.number(o, lp, "range", 4.0, 0.1, 100);
      s.lights.push_back(l);
    });
    each(w, p, "objects", [&](const json& o, const std::string& op) { object(o, op, s); });
    each(w, p, "persons", [&](const json& o, const std::string& pp) { person(o, pp, s); });
  }

  void events(const json& j, Scenario& s) const {
    each(j, "", "events", [&](const json& e, const std::string& ep) {
      if (!r_.object(e, ep, {"at", "do", "light", "object", "to"})) return;
      ScriptedEvent ev;
      ev.at = r_.number(e, ep, "at", {}, 0);
      ev.action = r_.string(e, ep, "do", {});
      bool light = ev.action == "light_off" || ev.action == "light_on";
      bool object = ev.action == "move_object" || ev.action == "remove_object";
      if (!light && !object) {
        r_.error(ep + "/do", "\"" + ev.action + "\" is not one of light_off, light_on, move_object, remove_object");
        return;
      }
      ev.target = r_.string(e, ep, light ? "light" : "object", {});
      if (ev.action == "move_object") ev.to = vec2(e, ep, "to");
      bool found = false;
      if (light)
        for (const auto& l : s.lights) found = found || l.name == ev.target;
      else
        for (const auto& o : s.objects) found = found || o.name == ev.target;
      if (!found && !ev.target.empty())
        r_.error(ep + (light ? "/light" : "/object"),
                 "no " + std::string(light ? "light" : "object") + " named \"" + ev.target + "\"");
      s.events.push_back(ev);
    });
    std::stable_sort(s.events.begin(), s.events.end(), [](const auto& a, const auto& b) { return a.at < b.at; });
  }

 private:
  JsonReader& r_;
  std::filesystem::path dir_;
};

// Splits walls where a door passes through them.
std::vector<Wall> cut_doors(const std::vector<Wall>& walls, const std::vector<Door>& doors) {
  std::vector<Wall> out;
  for (const auto& w : walls) {
    Vec2 d = w.b - w.a;
    double len = d.norm();
    Vec2 u = d / len;
    std::vector<std::pair<double, double>> cuts;
    for (const auto& door : doors) {
      Vec2 rel = door.at - w.a;
      double s = rel.dot(u);
      double off = std::abs(u.x() * rel.y() - u.y() * rel.x());
      if (off <= w.thickness / 2 + 0.05 && s >= 0 && s <= len)
        cuts.emplace_back(s - door.width / 2, s + door.width / 2);
    }
    std::sort(cuts.begin(), cuts.end());
    double from = 0;
    for (auto [c0, c1] : cuts) {
      if (c0 > from + 1e-3) {
        Wall piece = w;
        piece.a = w.a + u * from;
        piece.b = w.a + u * c0;
        out.push_back(piece);
      }
      from = std::max(from, c1);
    }
    if (len > from + 1e-3) {
      Wall piece = w;
      piece.a = w.a + u * from;
      piece.b = w.b;
      out.push_back(piece);
    }
  }
  return out;
}

}  // namespace

ScenarioResult load_scenario_text(std::string_view text, const std::string& file_name,
                                  const std::filesystem::path& base_dir) {
  ScenarioResult res;
  Scenario& s = res.scenario;
  s.file = file_name;
  json j;
  std::vector<JsonError> json_errors;
  if (!parse_json_strict(text, j, json_errors)) {
    for (const auto& e : json_errors) res.errors.push_back({file_name, e.pointer, e.message, e.line, e.column});
    return res;
  }
  JsonReader r(file_name, res.errors);
  ScenarioReader sr(r, base_dir);
  if (!r.object(j, "", {"fovea_scenario", "name", "doc", "seed", "duration", "robot", "camera", "world", "events"}))
    return res;
  if (r.integer(j, "", "fovea_scenario", {}, 0, 1000000) != kScenarioFormatVersion)
    r.error("/fovea_scenario", "this Fovea reads scenario format version " + std::to_string(kScenarioFormatVersion));
  s.name = r.string(j, "", "name", {});
  s.doc = r.string(j, "", "doc", "");
  s.seed = static_cast<uint64_t>(r.integer(j, "", "seed", 1, 0, 2147483647));
  s.duration = r.number(j, "", "duration", 60.0, 0.01, 86400);
  if (const json* rb = r.field(j, "", "robot", false)) sr.robot(*rb, s, res.errors);
  if (const json* c = r.field(j, "", "camera", true); c && r.object(*c, "/camera", {"rate", "exposure", "noise"})) {
    s.camera.rate = r.number(*c, "/camera", "rate", 10.0, 0.1, 1000);
    s.camera.exposure = r.number(*c, "/camera", "exposure", 0.02, 0, 1);
    s.camera.noise = r.number(*c, "/camera", "noise", 2.0, 0, 100);
  }
  if (const json* w = r.field(j, "", "world", false)) sr.world(*w, s);
  sr.events(j, s);
  s.walls = cut_doors(s.walls, s.doors);
  return res;
}

ScenarioResult load_scenario(const std::filesystem::path& file) {
  ScenarioResult res;
  std::ifstream probe(file);
  if (!probe) {
    res.errors.push_back({file.string(), "", "cannot open the scenario file"});
    return res;
  }
  std::stringstream ss;
  ss << probe.rdbuf();
  return load_scenario_text(ss.str(), file.string(), file.parent_path());
}

}  // namespace fovea::sim
