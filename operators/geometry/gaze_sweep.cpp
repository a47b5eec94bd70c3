#include "operators/geometry/gaze_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace fovea::ops {

NodeSpec GazeSweep::spec() {
  ParamSpec pan{"pan", ParamType::any_json, json::array({-1.2, -0.6, 0.0, 0.6, 1.2}), {}, {}, {},
                "pan angles of the grid (rad, > 0 = left)"};
  ParamSpec tilt{"tilt", ParamType::any_json, json::array({-0.35}), {}, {}, {}, "tilt angles of the grid (rad, > 0 = up)"};
  return SpecBuilder("gaze.sweep", "Sweeps the PTU over a grid of gaze directions once, collecting what it sees.")
      .input(kState, "state", InputMode::trigger, "PTU state")
      .input(kSeen, "seen", InputMode::latest, "objects seen meanwhile (array elements with an \"id\")", true)
      .input(kEntries, "entries", InputMode::latest, "database entries: only ids still in them are reported", true)
      .output(kCmd, "cmd", "absolute PTU target")
      .param(pan)
      .param(tilt)
      .number("dwell", 1.0, 0, 60, "seconds at each position after arrival")
      .number("tolerance", 0.02, 1e-4, 0.5, "rad: arrived when both axes are this close and the PTU stands")
      .event("sweep.position", {"index", "pan", "tilt"}, "a position's dwell starts")
      .event("sweep.finished", {"ids", "positions"}, "the last dwell is over; every id seen during the sweep");
}

namespace {

std::vector<double> angles(const json& j, const char* name) {
  if (!j.is_array() || j.empty())
    throw ConfigError(std::string(name) + ": must be a non-empty list of angles (rad)");
  std::vector<double> out;
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number() || std::abs(j[i].get<double>()) > 3.2)
      throw ConfigError(std::string(name) + "/" + std::to_string(i) + ": must be an angle in rad within ±3.2");
    out.push_back(j[i].get<double>());
  }
  return out;
}

}  // namespace

void GazeSweep::configure(const Params& p) {
  const std::vector<double> pans = angles(p.get<json>("pan"), "pan");
  const std::vector<double> tilts = angles(p.get<json>("tilt"), "tilt");
  grid_.clear();
  for (size_t row = 0; row < tilts.size(); ++row)
    for (size_t k = 0; k < pans.size(); ++k)
      grid_.push_back({pans[row % 2 ? pans.size() - 1 - k : k], tilts[row]});
  dwell_ = p.get<double>("dwell");
  tolerance_ = p.get<double>("tolerance");
  index_ = 0;
  arrived_at_ = -1;
  finished_ = false;
  ids_.clear();
}

void GazeSweep::collect(const Packet& seen) {
  if (!seen) return;  // a latest input repeats its packet: the set keeps each id once
  const json v = seen.value_json();
  if (!v.is_array()) return;
  for (const auto& o : v)
    if (o.is_object() && o.contains("id")) ids_.insert(o["id"].is_string() ? o["id"].get<std::string>() : o["id"].dump());
}

std::vector<std::string> GazeSweep::report(const JsonValue* entries) const {
  if (!entries || !entries->value.is_array()) return {ids_.begin(), ids_.end()};
  std::set<std::string> live;
  for (const auto& e : entries->value)
    if (e.is_object() && e.contains("id")) live.insert(e["id"].is_string() ? e["id"].get<std::string>() : e["id"].dump());
  std::vector<std::string> out;
  std::ranges::copy_if(ids_, std::back_inserter(out), [&](const std::string& id) { return live.contains(id); });
  return out;
}

void GazeSweep::process(Context& ctx) {
  const PtuState& s = *ctx.in(kState);
  if (arrived_at_ >= 0) collect(ctx.packet(kSeen));  // only what is seen while standing at a position
  const Target& t = grid_[index_];
  if (!finished_) {
    const double now = ctx.wave().stamp;
    if (arrived_at_ < 0 && !s.moving && std::abs(s.pan - t.pan) <= tolerance_ && std::abs(s.tilt - t.tilt) <= tolerance_) {
      arrived_at_ = now;
      ctx.emit("sweep.position", {{"index", index_}, {"pan", t.pan}, {"tilt", t.tilt}});
    }
    if (arrived_at_ >= 0 && now - arrived_at_ >= dwell_) {
      if (index_ + 1 < grid_.size()) {
        ++index_;
        arrived_at_ = -1;
      } else {
        finished_ = true;
        ctx.emit("sweep.finished", {{"ids", json(report(ctx.in(kEntries)))},
                                {"positions", grid_.size()}});
      }
    }
  }
  const Target& cmd = grid_[index_];
  ctx.out(kCmd, PtuCmd{PtuCmd::Mode::absolute, cmd.pan, cmd.tilt});
}

}  // namespace fovea::ops
