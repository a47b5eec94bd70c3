#include "hw/sim/world.hpp"

#include <algorithm>
#include <cmath>

namespace fovea::sim {

uint64_t mix_seed(uint64_t seed, std::string_view text, int64_t a, int64_t b) {
  uint64_t h = 1469598103934665603ull ^ seed;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  for (int64_t v : {a, b}) {
    h ^= static_cast<uint64_t>(v) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h += 0x9e3779b97f4a7c15ull;
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
    h ^= h >> 31;
  }
  return h;
}

namespace {

double path_length(const Person& p) {
  double len = 0;
  for (size_t i = 1; i < p.path.size(); ++i) len += (p.path[i] - p.path[i - 1]).norm();
  if (p.loop && p.path.size() > 1) len += (p.path.front() - p.path.back()).norm();
  return len;
}

}  // namespace

World::World(Scenario scenario)
    : s_(std::move(scenario)), duration_(s_.duration), base_(s_.robot.base, s_.start, 0, s_.seed),
      ptu_(s_.robot.pan, s_.robot.tilt, s_.start_pan, s_.start_tilt) {
  for (const auto& w : s_.walls) add_wall(w, static_);
  for (const auto& l : s_.lights) {
    if (l.kind != Light::Kind::window) continue;
    // A bright panel on the wall behind the window's light position.
    Vec3 at = l.pos - Vec3(l.normal.x(), l.normal.y(), 0) * 0.02;
    Primitive p = make_box(at, Vec3(0.1, l.width, l.height), std::atan2(l.normal.y(), l.normal.x()),
                           Color::Constant(std::min(1.0, 0.75 + 0.2 * l.intensity)));
    p.emissive = true;
    static_.push_back(p);
  }
  for (const auto& e : s_.events) {
    WorldEvent we{e.at, "sim." + e.action, json::object()};
    we.payload[e.action.find("light") == 0 ? "light" : "object"] = e.target;
    if (e.action == "move_object") we.payload["to"] = {e.to.x(), e.to.y()};
    if (e.action == "move_object") we.name = "sim.object_moved";
    if (e.action == "remove_object") we.name = "sim.object_removed";
    timeline_.push_back(we);
  }
  for (const auto& p : s_.persons) {
    json shirt = p.shirt_names;
    timeline_.push_back(
        {p.enter, "sim.person_enters", {{"person", p.name}, {"shirt", shirt}, {"at", {p.path[0].x(), p.path[0].y()}}}});
    if (p.exit && !p.loop && p.speed > 0)
      timeline_.push_back({p.enter + path_length(p) / p.speed,
                           "sim.person_leaves",
                           {{"person", p.name}, {"at", {p.path.back().x(), p.path.back().y()}}}});
  }
  std::stable_sort(timeline_.begin(), timeline_.end(), [](const auto& a, const auto& b) { return a.at < b.at; });
}

double World::duration() const {
  std::lock_guard lock(mu_);
  return duration_;
}

void World::set_duration(double seconds) {
  std::lock_guard lock(mu_);
  duration_ = seconds;
}

bool World::blocked(const BasePose& p, double t) const {
  double r = s_.robot.footprint_radius;
  for (const auto& w : s_.walls) {
    Vec2 a = w.a, d = w.b - w.a, q(p.x, p.y);
    double s = std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    if ((a + s * d - q).norm() < r + w.thickness / 2) return true;
  }
  for (size_t i = 0; i < s_.objects.size(); ++i) {
    const Object& o = s_.objects[i];
    if (o.z > 0.3) continue;  // on a table: the table's legs are what the base meets
    auto at = object_at(i, t);
    if (at && (*at - Vec2(p.x, p.y)).norm() < r + std::max(o.size.x(), o.size.y()) / 2) return true;
  }
  return false;
}

void World::advance_locked(double t) {
  auto go = [&](double until) {
    bool was = base_.collided();
    base_.advance_to(until, [&](const BasePose& p) { return blocked(p, base_.time()); });
    if (base_.collided() && !was)
      device_events_.push_back({base_.time(), "sim.collision", {{"x", base_.pose().x}, {"y", base_.pose().y}}});
  };
  // Script commands at their own times, so a late question changes nothing.
  for (;;) {
    double next = INFINITY;
    if (!base_external_ && next_drive_ < s_.drive.size()) next = std::min(next, s_.drive[next_drive_].at);
    if (!ptu_external_ && next_gaze_ < s_.gaze.size()) next = std::min(next, s_.gaze[next_gaze_].at);
    if (next > t) break;
    go(next);
    ptu_.advance_to(next);
    if (!base_external_ && next_drive_ < s_.drive.size() && s_.drive[next_drive_].at <= next)
      base_.command(s_.drive[next_drive_++].twist, next);
    if (!ptu_external_ && next_gaze_ < s_.gaze.size() && s_.gaze[next_gaze_].at <= next)
      ptu_.command(s_.gaze[next_gaze_++].cmd, next);
  }
  go(t);
  ptu_.advance_to(t);
}

RobotState World::robot_at(double t) {
  std::lock_guard lock(mu_);
  advance_locked(t);
  return {base_.pose(), base_.odometry(), ptu_.state(), base_.time()};
}

void World::command_base(const Twist& cmd, double t) {
  std::lock_guard lock(mu_);
  advance_locked(t);
  base_external_ = true;
  base_.command(cmd, t);
}

void World::command_ptu(const PtuCmd& cmd, double t) {
  std::lock_guard lock(mu_);
  advance_locked(t);
  ptu_external_ = true;
  ptu_.command(cmd, t);
}

std::vector<WorldEvent> World::take_device_events() {
  std::lock_guard lock(mu_);
  return std::exchange(device_events_, {});
}

std::optional<PersonPose> World::person_at(size_t index, double t) const {
  const Person& p = s_.persons.at(index);
  if (t < p.enter) return std::nullopt;
  std::vector<Vec2> pts = p.path;
  if (p.loop && pts.size() > 1) pts.push_back(pts.front());
  double total = 0;
  for (size_t i = 1; i < pts.size(); ++i) total += (pts[i] - pts[i - 1]).norm();
  double s = (t - p.enter) * p.speed;
  if (p.loop && total > 0) s = std::fmod(s, total);
  if (s >= total && p.exit && !p.loop && pts.size() > 1) return std::nullopt;
  PersonPose out{pts.back(), 0};
  if (pts.size() > 1) {
    Vec2 d = pts.back() - pts[pts.size() - 2];
    out.heading = std::atan2(d.y(), d.x());
  }
  for (size_t i = 1; i < pts.size(); ++i) {
    Vec2 d = pts[i] - pts[i - 1];
    double len = d.norm();
    if (s <= len && len > 0) {
      out.pos = pts[i - 1] + d * (s / len);
      out.heading = std::atan2(d.y(), d.x());
      break;
    }
    s -= len;
  }
  return out;
}

std::optional<Vec2> World::object_at(size_t index, double t) const {
  const Object& o = s_.objects.at(index);
  std::optional<Vec2> pos = o.pos;
  for (const auto& e : s_.events) {
    if (e.at > t) break;
    if (e.target != o.name) continue;
    if (e.action == "move_object") pos = e.to;
    if (e.action == "remove_object") pos.reset();
  }
  return pos;
}

bool World::light_on(size_t index, double t) const {
  const Light& l = s_.lights.at(index);
  bool on = true;
  for (const auto& e : s_.events) {
    if (e.at > t) break;
    if (e.target == l.name && e.action == "light_off") on = false;
    if (e.target == l.name && e.action == "light_on") on = true;
  }
  return on;
}

Scene World::scene_at(double t) const {
  Scene sc;
  sc.prims = static_;
  for (size_t i = 0; i < s_.objects.size(); ++i) {
    auto at = object_at(i, t);
    if (!at) continue;
    Object o = s_.objects[i];
    o.pos = *at;
    add_object(o, sc.prims);
  }
  for (size_t i = 0; i < s_.persons.size(); ++i)
    if (auto pp = person_at(i, t)) add_person(s_.persons[i], pp->pos, pp->heading, sc.prims);
  for (size_t i = 0; i < s_.lights.size(); ++i) {
    if (!light_on(i, t)) continue;
    const Light& l = s_.lights[i];
    sc.lights.push_back({l.kind, l.pos.cast<float>(),
                         Eigen::Vector3f(static_cast<float>(l.normal.x()), static_cast<float>(l.normal.y()), 0),
                         static_cast<float>(l.intensity), static_cast<float>(l.range)});
  }
  sc.rooms = s_.rooms;
  sc.floor = s_.floor_color;
  sc.ceiling = s_.ceiling_color;
  sc.ceiling_height = static_cast<float>(s_.ceiling_height);
  sc.ambient = static_cast<float>(s_.ambient);
  return sc;
}

Eigen::Isometry3d World::camera_pose(const BasePose& base, const PtuState& ptu, int camera) const {
  return fovea::planar(base.x, base.y, base.heading) * fovea::base_to_camera(s_.robot, ptu.pan, ptu.tilt, camera);
}

Eigen::Isometry3d World::camera_pose(const RobotState& r, int camera) const {
  return camera_pose(r.pose, r.ptu, camera);
}

Scan World::laser_scan(const RobotState& r, int64_t seq) const {
  const fovea::LaserSpec& spec = s_.robot.laser;
  Scene sc = scene_at(r.time);
  Eigen::Isometry3d T = fovea::planar(r.pose.x, r.pose.y, r.pose.heading) * spec.mount.transform();
  Eigen::Vector3f o = T.translation().cast<float>();
  std::vector<const Primitive*> near;
  for (const auto& p : sc.prims)
    if (p.lo.z() <= o.z() + 0.01f && p.hi.z() >= o.z() - 0.01f) near.push_back(&p);
  Scan s;
  s.angle_min = spec.angle_min;
  s.angle_increment = (spec.angle_max - spec.angle_min) / (spec.beams - 1);
  s.range_min = spec.range_min;
  s.range_max = spec.range_max;
  s.ranges.resize(static_cast<size_t>(spec.beams));
  uint64_t seed = mix_seed(s_.seed, "laser", seq);
  for (int i = 0; i < spec.beams; ++i) {
    double a = spec.angle_min + i * s.angle_increment;
    Eigen::Vector3f d = (T.linear() * Eigen::Vector3d(std::cos(a), std::sin(a), 0)).cast<float>();
    float best = INFINITY, t = 0;
    for (const Primitive* p : near)
      if (p->intersect(o, d, 1e-4f, t) && t < best) best = t;
    if (d.z() < -1e-6f) best = std::min(best, -o.z() / d.z());
    double range = best;
    if (std::isfinite(range) && spec.noise > 0) {
      // Box–Muller from two hashed uniforms: the same beam of the same scan always gets the same noise.
      uint64_t h = mix_seed(seed, "beam", i);
      double u1 = (static_cast<double>(h >> 11) + 0.5) / 9007199254740992.0;
      double u2 = (static_cast<double>(mix_seed(h, "u2") >> 11) + 0.5) / 9007199254740992.0;
      range += spec.noise * std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
    }
    if (range > spec.range_max || range < spec.range_min) range = INFINITY;
    s.ranges[static_cast<size_t>(i)] = static_cast<float>(range);
  }
  return s;
}

}  // namespace fovea::sim
