#include "operators/objects/object_database.hpp"

#include <algorithm>
#include <charconv>
#include <set>
#include <tuple>

#include "operators/classify/object_geometry.hpp"

namespace fovea {

namespace {

Eigen::Vector3d point(const std::array<double, 3>& p) { return {p[0], p[1], p[2]}; }

bool compatible(const Object& entry, const Object& seen) {
  return entry.type == seen.type && (entry.color == seen.color || entry.color.empty() || seen.color.empty());
}

std::optional<int> id_number(const std::string& id) {
  constexpr std::string_view prefix = "obj-";
  if (id.size() <= prefix.size() || id.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
  int n = 0;
  const char* end = id.data() + id.size();
  auto [ptr, ec] = std::from_chars(id.data() + prefix.size(), end, n);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return n;
}

std::array<double, 3> base_pose(const Pose& pose) {
  return {pose.x.value_or(0), pose.y.value_or(0), pose.heading.value_or(0)};
}

}  // namespace

json DatabaseEntry::to_json() const {
  json j = {{"id", id},
            {"type", object.type},
            {"color", object.color},
            {"features", fovea::to_json(static_cast<const Blob&>(object))},
            {"refpoint", refpoint},
            {"misses", misses}};
  if (object.pos3d) j["pos3d"] = *object.pos3d;
  if (object.pos2d) j["pos2d"] = *object.pos2d;
  if (object.distance) j["distance"] = *object.distance;
  return j;
}

json DatabaseChange::payload() const {
  json j = entry.to_json();
  j["reason"] = reason;
  return j;
}

void ObjectDatabase::set_settings(Settings settings) {
  std::lock_guard lock(mu_);
  settings_ = std::move(settings);
}

double ObjectDatabase::radius_of(const std::string& type) const {
  auto it = settings_.radius.find(type);
  return it == settings_.radius.end() ? settings_.default_radius : it->second;
}

DatabaseEntry& ObjectDatabase::assert_new(const Object& o, const Pose& pose, std::vector<DatabaseChange>& changes) {
  const int n = next_id_++;
  DatabaseEntry e{"obj-" + std::to_string(n), o, base_pose(pose), 0};
  e.object.id = e.id;
  auto& stored = entries_.emplace(n, std::move(e)).first->second;
  changes.push_back({DatabaseChange::Kind::assert_entry, stored, "observed"});
  return stored;
}

std::vector<DatabaseChange> ObjectDatabase::observe(Objects& observed, const InView& in_view, const Pose& pose) {
  std::lock_guard lock(mu_);
  std::vector<DatabaseChange> changes;
  std::set<int> claimed;  // entries observed (or replaced) this frame

  // 1. Nearest compatible pairs first, each observation and entry at most once.
  std::vector<std::tuple<double, size_t, int>> pairs;
  for (size_t i = 0; i < observed.size(); ++i) {
    if (!observed[i].pos3d) continue;
    for (const auto& [n, e] : entries_) {
      const double d = (point(*e.object.pos3d) - point(*observed[i].pos3d)).norm();
      if (d <= radius_of(e.object.type) && compatible(e.object, observed[i])) pairs.emplace_back(d, i, n);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> placed(observed.size(), false);
  for (const auto& [d, i, n] : pairs) {
    if (placed[i] || claimed.count(n)) continue;
    DatabaseEntry& e = entries_.at(n);
    e.object = observed[i];
    e.object.id = e.id;
    e.refpoint = base_pose(pose);
    e.misses = 0;
    observed[i].id = e.id;
    placed[i] = true;
    claimed.insert(n);
  }

  // 2./3. The rest, in input order: replace the nearest unclaimed entry in its region, or add.
  for (size_t i = 0; i < observed.size(); ++i) {
    if (placed[i] || !observed[i].pos3d) continue;
    const Eigen::Vector3d p = point(*observed[i].pos3d);
    std::optional<int> nearest;
    double best = 0;
    for (const auto& [n, e] : entries_) {
      const double d = (point(*e.object.pos3d) - p).norm();
      if (claimed.count(n) || d > radius_of(e.object.type) || (nearest && d >= best)) continue;
      nearest = n;
      best = d;
    }
    if (nearest) {
      changes.push_back({DatabaseChange::Kind::retract_entry, entries_.at(*nearest), "replaced"});
      entries_.erase(*nearest);
    }
    DatabaseEntry& e = assert_new(observed[i], pose, changes);
    observed[i].id = e.id;
    claimed.insert(id_number(e.id).value_or(0));
  }

  // 4. Misses of entries in view; entries out of view are left alone.
  for (auto it = entries_.begin(); it != entries_.end();) {
    DatabaseEntry& e = it->second;
    if (claimed.count(it->first) || !in_view(point(*e.object.pos3d)) || ++e.misses < settings_.miss_frames) {
      ++it;
      continue;
    }
    changes.push_back({DatabaseChange::Kind::retract_entry, e, "missed"});
    it = entries_.erase(it);
  }

  for (auto& [n, e] : entries_) e.object.pos2d = polar_from_base(point(*e.object.pos3d), pose);
  for (auto& o : observed)
    if (o.pos3d) o.pos2d = polar_from_base(point(*o.pos3d), pose);
  // The changes carry the entries as asserted; give assertions their current pos2d too.
  for (auto& c : changes)
    if (c.kind == DatabaseChange::Kind::assert_entry) c.entry.object.pos2d = polar_from_base(point(*c.entry.object.pos3d), pose);
  return changes;
}

std::vector<DatabaseChange> ObjectDatabase::reset() {
  std::lock_guard lock(mu_);
  std::vector<DatabaseChange> changes;
  for (const auto& [n, e] : entries_) changes.push_back({DatabaseChange::Kind::retract_entry, e, "reset"});
  entries_.clear();
  return changes;
}

std::optional<DatabaseEntry> ObjectDatabase::find(const std::string& id) const {
  std::lock_guard lock(mu_);
  std::optional<int> n = id_number(id);
  if (!n) return std::nullopt;
  auto it = entries_.find(*n);
  if (it == entries_.end()) return std::nullopt;
  return it->second;
}

std::vector<DatabaseEntry> ObjectDatabase::entries() const {
  std::lock_guard lock(mu_);
  std::vector<DatabaseEntry> out;
  for (const auto& [n, e] : entries_) out.push_back(e);
  return out;
}

json ObjectDatabase::to_json() const {
  json out = json::array();
  for (const auto& e : entries()) out.push_back(e.to_json());
  return out;
}

json ObjectDatabase::reply(const json& request) const {
  if (!request.is_object() || !request.contains("id") || !request["id"].is_string())
    return {{"error", "a request is {\"id\": \"obj-N\"}"}, {"request", request}};
  const std::string id = request["id"].get<std::string>();
  if (std::optional<DatabaseEntry> e = find(id)) return e->to_json();
  return {{"id", id}, {"error", "unknown id"}};
}

}  // namespace fovea
