#pragma once
// gaze.sweep — moves the PTU over a grid of gaze directions, dwelling at each, once: the
// vision server's `fullsearch` looks over the whole visible area without moving the base
// (paper §3.4). While it sweeps it collects the identifiers of the objects it is shown, and when
// the last position's dwell is over it reports them all.
//
// Inputs:   state (ptu_state, trigger)  the PTU's state: each one advances the sweep
//           seen  (any, latest, optional) objects seen meanwhile (e.g. objects.database's
//                                       `objects`): every array element with an "id" is collected
//           entries (json, latest, optional) the database's entries (objects.database `entries`):
//                                       when connected, the report keeps only the collected ids
//                                       that are still entries at the end — the database replaces
//                                       an id when a later view classifies the object differently,
//                                       and a replaced id names nothing any more
// Outputs:  cmd   (ptu_cmd)             the current target, absolute, on every state (so the
//                                       PTU's command deadline never fires during a sweep)
// Params:   pan (json list of rad, default [-1.2, -0.6, 0, 0.6, 1.2]), tilt (json list of rad,
//           default [-0.35]); the grid is visited row by row, alternating direction;
//           dwell (s, default 1.0) after the PTU has arrived; tolerance (rad, default 0.02)
// Events:   sweep.position {index, pan, tilt} when a position's dwell starts;
//           sweep.finished {ids, positions} once, after the last dwell
//
// Arrival is the PTU's own state (within `tolerance` and not moving), not a timer, so a slow or
// limited PTU still dwells the full time at each position.

#include <set>
#include <string>
#include <vector>

#include "engine/node.hpp"

namespace fovea::ops {

class GazeSweep final : public Node {
 public:
  static constexpr In<PtuState> kState{0};
  static constexpr In<AnyPacket> kSeen{1};
  static constexpr In<JsonValue> kEntries{2};
  static constexpr Out<PtuCmd> kCmd{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;

 private:
  struct Target {
    double pan, tilt;
  };
  void collect(const Packet& seen);
  std::vector<std::string> report(const JsonValue* entries) const;

  std::vector<Target> grid_;
  double dwell_ = 1, tolerance_ = 0.02;
  size_t index_ = 0;
  double arrived_at_ = -1;  // stamp of arrival at grid_[index_], -1 = not there yet
  bool finished_ = false;
  std::set<std::string> ids_;
};

}  // namespace fovea::ops
