#include "operators/classify/objects.hpp"

#include <algorithm>
#include <set>

#include "operators/classify/object_geometry.hpp"
#include "robot/camera_geometry.hpp"

namespace fovea::ops {

namespace {

// The model base and the object list against it, for validation before the node exists.
Diagnostics check_models(const json& params, const std::filesystem::path&) {
  ModelBase base;
  Diagnostics errors = load_model_base(params.at("models").get<std::string>(), base);
  if (errors.empty()) read_object_list(params.at("objects"), base, "/params/objects", errors);
  return errors;
}

}  // namespace

NodeSpec ClassifyObjects::spec() {
  return SpecBuilder("classify.objects",
                     "Classifies blobs as objects of the active object list by tilt-dependent feature bounds.")
      .input(kBlobs, "blobs", InputMode::trigger, "colour blobs of one frame (its pose gives the tilt)")
      .output(kObjects, "objects", "blobs that passed exactly one model of the list, with type and position")
      .path("models", nullptr, "object model base (graphs/models/objects.json)")
      .param({"objects",
              ParamType::any_json,
              json::array(),
              {},
              {},
              {},
              "object list of the active command: [{\"type\", \"color\"}], notype/nocolor match any",
              true})
      .number("default_tilt", -0.35, -1.6, 1.6, "PTU tilt (rad, < 0 looks down) for frames without a pose", true)
      .path("robot", "", "robot description (graphs/robots/b21.json) for pos3d, distance and pos2d; empty: none")
      .event("object.found", {"type", "color", "bbox", "size", "pos3d", "distance"},
             "an object of the list was classified in this frame (payload: the object)")
      .check(check_models);
}

void ClassifyObjects::configure(const Params& p) {
  base_ = load_model_base_or_throw(p.get<std::string>("models"));
  robot_ = robot_param(p.get<std::string>("robot"));
  update(p);
}

void ClassifyObjects::update(const Params& p) {
  set_object_list(p.at("objects"));  // throws before anything changes
  default_tilt_ = p.get<double>("default_tilt");
}

void ClassifyObjects::set_object_list(const json& list) {
  Diagnostics errors;
  std::vector<ObjectRequest> requests = read_object_list(list, base_, "/params/objects", errors);
  if (!errors.empty()) {
    std::string msg = "objects: not an object list of " + base_.file + ":";
    for (const auto& e : errors) msg += "\n  " + format(e);
    throw ConfigError(msg);
  }
  std::set<std::string> types;
  for (const auto& q : requests) types.insert(q.type);
  single_ = types.size() == 1 && *types.begin() != kNoType ? base_.find(*types.begin()) : nullptr;
  requests_ = std::move(requests);
}

std::optional<std::string> ClassifyObjects::classify(const Blob& blob, double tilt) const {
  return classify(blob, tilt, single_ ? nullptr : only_fit(blob, tilt));
}

std::optional<std::string> ClassifyObjects::classify(const Blob& blob, double tilt, const ObjectModel* fit) const {
  auto requested = [&](const std::string& type) {
    for (const auto& q : requests_)
      if (q.matches(type, blob.color)) return true;
    return false;
  };
  if (single_) {
    if (requested(single_->type) && single_->has_color(blob.color) && single_->fits(blob, tilt)) return single_->type;
    return std::nullopt;
  }
  // Several types may be asked for: the blob must fit exactly one model of the whole base.
  if (fit && requested(fit->type)) return fit->type;
  return std::nullopt;
}

const ObjectModel* ClassifyObjects::only_fit(const Blob& blob, double tilt) const {
  const ObjectModel* fit = nullptr;
  for (const auto& [type, model] : base_.models) {
    if (!model.has_color(blob.color) || !model.fits(blob, tilt)) continue;
    if (fit) return nullptr;  // ambiguous
    fit = &model;
  }
  return fit;
}

void ClassifyObjects::process(Context& ctx) {
  const Blobs* blobs = ctx.in(kBlobs);
  if (!blobs) return;
  const Pose& pose = frame_pose(ctx, kBlobs.index);
  const double tilt = pose.tilt.value_or(default_tilt_);
  std::optional<CameraView> view;
  if (robot_) view = camera_view(*robot_, pose);

  // Whole blobs first; a part (blob.extract's split) only when nothing of its blob was named:
  // the parts are a second reading of a blob that fits no model, not more objects beside it. A
  // part with its caps put back (`rejoins`, a part of the same blob) and that part are two
  // readings of one piece: the first named (the larger, which comes first) is the only one.
  Objects out;
  std::vector<char> named(blobs->size(), 0);  // a whole named (or ambiguous), or a piece read
  const auto index_in = [&](const std::optional<int>& k) {
    return k && *k >= 0 && static_cast<size_t>(*k) < blobs->size();
  };
  const auto piece_of = [&](size_t i, const Blob& b) {
    if (!index_in(b.rejoins)) return i;
    const auto k = static_cast<size_t>(*b.rejoins);
    return (*blobs)[k].part_of == b.part_of ? k : i;
  };
  const auto name = [&](const Blob& b, const std::string& type) {
    Object o{b, type};
    o.part_of.reset();  // indices into the blobs, not the objects
    o.rejoins.reset();
    if (view) locate_object(o, *view, pose);
    ctx.emit("object.found", to_json(o));
    out.push_back(std::move(o));
  };
  // A blob that fits one model of the base while a part cut from it fits another alone is
  // ambiguous, as a blob that fits two models is (one object, or two?): neither it nor its parts
  // are named, whichever types the list asks for. (A red ball's edge beside a red cylinder: the
  // union is a block, its larger part the cylinder.) Not with a single type asked for, which
  // reads a blob against that model only. A blob that fits two models has its parts read.
  std::vector<const ObjectModel*> fits(blobs->size(), nullptr);  // each blob's one model of the base
  std::vector<std::set<std::string>> part_fits(blobs->size());
  if (!single_)
    for (size_t i = 0; i < blobs->size(); ++i) {
      const Blob& b = (*blobs)[i];
      fits[i] = only_fit(b, tilt);
      if (fits[i] && index_in(b.part_of)) part_fits[static_cast<size_t>(*b.part_of)].insert(fits[i]->type);
    }
  for (size_t i = 0; i < blobs->size(); ++i) {
    const Blob& b = (*blobs)[i];
    if (index_in(b.part_of)) continue;
    if (const ObjectModel* fit = fits[i]) {
      const auto& others = part_fits[i];
      if (std::any_of(others.begin(), others.end(), [&](const std::string& t) { return t != fit->type; })) {
        named[i] = 1;  // ambiguous: its parts are not read either
        continue;
      }
    }
    if (std::optional<std::string> type = classify(b, tilt, fits[i])) {
      named[i] = 1;
      name(b, *type);
    }
  }
  for (size_t i = 0; i < blobs->size(); ++i) {
    const Blob& b = (*blobs)[i];
    if (!index_in(b.part_of)) continue;
    const size_t piece = piece_of(i, b);
    if (named[static_cast<size_t>(*b.part_of)] || named[piece]) continue;
    if (std::optional<std::string> type = classify(b, tilt, fits[i])) {
      named[piece] = 1;
      name(b, *type);
    }
  }
  ctx.out(kObjects, std::move(out));
}

}  // namespace fovea::ops
