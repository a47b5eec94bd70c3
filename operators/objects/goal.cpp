#include "operators/objects/goal.hpp"

namespace fovea::ops {

NodeSpec ObjectGoal::spec() {
  return SpecBuilder("objects.goal", "The last known position of an object as a point goal for motion control.")
      .input(kTick, "tick", InputMode::trigger, "anything periodic, e.g. the odometry")
      .input(kEntries, "entries", InputMode::latest, "objects.database entries", true)
      .output(kGoal, "goal", "point goal in the odometry frame, when the position changes")
      .text("id", "", "identifier of the object (obj-N)", true)
      .number("keep_distance", 0.5, 0, 10, "stop this far short of the object (m)", true)
      .event("object.unknown", {"id"}, "the entries hold no such identifier with a position");
}

void ObjectGoal::configure(const Params& p) {
  const std::string id = p.get<std::string>("id");
  if (id != id_) sent_.reset(), reported_unknown_ = false;
  id_ = id;
  keep_ = p.get<double>("keep_distance");
}

void ObjectGoal::process(Context& ctx) {
  const JsonValue* entries = ctx.in(kEntries);
  const json* found = nullptr;
  if (entries && entries->value.is_array())
    for (const auto& e : entries->value)
      if (e.is_object() && e.value("id", "") == id_ && e.contains("pos3d") && e["pos3d"].is_array() &&
          e["pos3d"].size() >= 2)
        found = &e;
  if (!found) {
    if (!reported_unknown_) ctx.emit("object.unknown", {{"id", id_}});
    reported_unknown_ = true;
    return;
  }
  const std::array<double, 2> at{(*found)["pos3d"][0].get<double>(), (*found)["pos3d"][1].get<double>()};
  if (sent_ && *sent_ == at) return;
  sent_ = at;
  Goal g;
  g.kind = Goal::Kind::point;
  g.x = at[0];
  g.y = at[1];
  g.keep_distance = keep_;
  ctx.out(kGoal, g);
}

}  // namespace fovea::ops
