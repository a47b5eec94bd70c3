#include "operators/objects/select.hpp"

namespace fovea::ops {

NodeSpec ObjectSelect::spec() {
  return SpecBuilder("objects.select", "Follows one identified object: its blob for gaze, a goal for motion control.")
      .input(kObjects, "objects", InputMode::trigger, "identified objects of a frame (objects.database)")
      .output(kTarget, "target", "the selected object as a one-blob list; empty when not seen this frame")
      .output(kGoal, "goal", "relative goal (bearing, range) to the object, when it has a pos2d")
      .text("id", "", "identifier of the object to follow (obj-N)", true)
      .integer("lost_frames", 5, 0, 1000, "missed frames in a row tolerated before object.lost", true)
      .number("reach", 0.6, 0, 10, "range (m) at which object.reached fires", true)
      .number("keep_distance", 0.5, 0, 10, "stop this far short of the object (m), carried in the goal", true)
      .event("object.found", {"id"}, "first sighting, and every re-detection after object.lost")
      .event("object.lost", {"id", "missed"}, "more than lost_frames frames in a row without it")
      .event("object.reached", {"id", "distance"}, "once, when its range is at most reach");
}

void ObjectSelect::configure(const Params& p) {
  update(p);
  missed_ = 0;
  seen_ = reached_ = false;
  lost_ = true;
}

void ObjectSelect::update(const Params& p) {
  const std::string id = p.get<std::string>("id");
  if (id != id_) {  // a new object: its history starts over
    missed_ = 0;
    seen_ = reached_ = false;
    lost_ = true;
  }
  id_ = id;
  lost_frames_ = p.get<int64_t>("lost_frames");
  reach_ = p.get<double>("reach");
  keep_ = p.get<double>("keep_distance");
}

void ObjectSelect::process(Context& ctx) {
  const Objects& objects = *ctx.in(kObjects);
  const Object* mine = nullptr;
  for (const auto& o : objects)
    if (o.id && *o.id == id_) mine = &o;
  if (!mine) {
    ctx.out(kTarget, Blobs{});
    ++missed_;
    if (seen_ && !lost_ && missed_ > lost_frames_) {
      lost_ = true;
      ctx.emit("object.lost", {{"id", id_}, {"missed", missed_}});
    }
    return;
  }
  missed_ = 0;
  if (lost_) {
    lost_ = false;
    seen_ = true;
    ctx.emit("object.found", {{"id", id_}});
  }
  ctx.out(kTarget, Blobs{static_cast<const Blob&>(*mine)});
  if (mine->pos2d) {
    const double bearing = (*mine->pos2d)[0], range = (*mine->pos2d)[1];
    Goal g;
    g.kind = Goal::Kind::relative;
    g.heading = bearing;
    g.distance = range;
    g.keep_distance = keep_;
    ctx.out(kGoal, g);
    if (!reached_ && range <= reach_) {
      reached_ = true;
      ctx.emit("object.reached", {{"id", id_}, {"distance", range}});
    }
  }
}

}  // namespace fovea::ops
