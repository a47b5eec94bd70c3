#include "operators/objects/database.hpp"

#include <cmath>
#include <numbers>

#include "operators/classify/model_base.hpp"
#include "operators/classify/object_geometry.hpp"
#include "robot/camera_geometry.hpp"

namespace fovea::ops {

namespace {

// The model base, for validation before the node exists.
Diagnostics check_models(const json& params, const std::filesystem::path&) {
  const auto path = params.at("models").get<std::string>();
  ModelBase base;
  return path.empty() ? Diagnostics{} : load_model_base(path, base);
}

}  // namespace

NodeSpec ObjectsDatabase::spec() {
  return SpecBuilder("objects.database",
                     "Object database: identifiers kept across frames by position, kb.assert/kb.retract events.")
      .input(kObjectsIn, "objects", InputMode::trigger, "classified objects with pos3d (frame pose = view)", true)
      .input(kRequest, "request", InputMode::trigger, "{\"id\": \"obj-N\"}: answered on reply", true)
      .input(kReset, "reset", InputMode::trigger, "any packet empties the database", true)
      .input(kTick, "tick", InputMode::trigger,
             "runs the node without a classifier (the base behaviour's odometry); changes nothing", true)
      .output(kObjects, "objects", "the objects with their identifiers")
      .output(kEntries, "entries", "every entry of the database (array)")
      .output(kReply, "reply", "the entry a request asked for, or {\"id\", \"error\"}")
      .path("models", "", "model base whose per-type \"radius\" bounds an entry's region; empty: radius for all")
      .number("radius", 0.5, 0.01, 10, "region radius (m) of types the model base gives none", true)
      .integer("miss_frames", 5, 1, 1000, "frames in a row in view but not seen before an entry is retracted", true)
      .path("robot", "", "robot description: an entry is in view when its pos3d projects into the image")
      .number("fov", 0, 0, std::numbers::pi, "without robot: horizontal field of view (rad) around the pan", true)
      .number("fov_range", 6, 0, 100, "without robot: how far (m) the field of view reaches", true)
      .event("kb.assert", {"id", "type", "color", "pos3d", "pos2d", "distance", "refpoint", "features", "reason"},
             "a new entry (a new object, or one that replaced an incompatible entry)")
      .event("kb.retract", {"id", "type", "color", "pos3d", "pos2d", "distance", "refpoint", "features", "reason"},
             "an entry was deleted: replaced, missed (miss_frames in view) or reset")
      .event("kb.reset", {"retracted"},
             "after a reset's retractions: the database is empty (the reset skill ends on it)")
      .check(check_models);
}

void ObjectsDatabase::configure(const Params& p) {
  model_radius_.clear();
  if (auto path = p.get<std::string>("models"); !path.empty())
    for (const auto& [type, model] : load_model_base_or_throw(path).models)
      if (model.radius) model_radius_[type] = *model.radius;
  robot_ = robot_param(p.get<std::string>("robot"));
  update(p);
}

void ObjectsDatabase::update(const Params& p) {
  db_->set_settings({p.get<double>("radius"), model_radius_, p.get<int>("miss_frames")});
  fov_ = p.get<double>("fov");
  fov_range_ = p.get<double>("fov_range");
}

bool ObjectsDatabase::in_view(const Eigen::Vector3d& point, const Pose& pose) const {
  if (robot_) {
    std::optional<CameraView> view = camera_view(*robot_, pose);
    return view && in_image(*view, point);
  }
  if (fov_ <= 0) return false;
  const auto [bearing, range] = polar_from_base(point, pose);
  const double off = std::remainder(bearing - pose.pan.value_or(0), 2 * std::numbers::pi);
  return std::abs(off) <= fov_ / 2 && range <= fov_range_;
}

void ObjectsDatabase::process(Context& ctx) {
  std::vector<DatabaseChange> changes;
  const bool reset = static_cast<bool>(ctx.packet(kReset));
  if (reset) changes = db_->reset();
  const Objects* objects = ctx.in(kObjectsIn);
  if (objects) {
    const Pose& pose = frame_pose(ctx, kObjectsIn.index);
    Objects out = *objects;
    auto seen = db_->observe(
        out, [&](const Eigen::Vector3d& p) { return in_view(p, pose); }, pose);
    changes.insert(changes.end(), std::make_move_iterator(seen.begin()), std::make_move_iterator(seen.end()));
    ctx.out(kObjects, std::move(out));
  }
  const size_t retracted = reset ? changes.size() : 0;
  for (const auto& c : changes) ctx.emit(c.event_name(), c.payload());
  if (reset) ctx.emit("kb.reset", {{"retracted", retracted}});
  if (objects || reset) ctx.out(kEntries, JsonValue{db_->to_json()});
  if (const JsonValue* request = ctx.in(kRequest)) ctx.out(kReply, JsonValue{db_->reply(request->value)});
}

}  // namespace fovea::ops
