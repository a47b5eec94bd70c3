#pragma once
// flow.report — turns a stream of lists into one event: the first time its input holds a
// non-empty list (or, with `once` off, every time the set of identifiers changes), it emits
// `event` with the identifiers and the elements. The vision server's `search` ends with it:
// objects.database's identified objects → `search.found` {ids, objects}, which the skill
// declaration maps to `search.finished` (skills/vision/search-object.json).
//
// Inputs:   in (any, trigger)  a list, e.g. `objects`; elements are read through the type's JSON
//                              form (DESIGN §13), so any list type works
// Outputs:  none
// Params:   event (string, default "report"), field (string, default "id": elements without it
//           are ignored), once (bool, default true), min_count (integer, default 1),
//           max_count (integer, default -1 = no limit). min_count 0 with max_count 0 reports
//           the first EMPTY list: the reset skill ends on the database's empty entries
// Events:   <event> {ids, objects}

#include <set>
#include <string>

#include "engine/node.hpp"

namespace fovea::ops {

class Report final : public Node {
 public:
  static constexpr In<AnyPacket> kIn{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;

 private:
  std::string event_, field_;
  bool once_ = true, fired_ = false;
  int64_t min_count_ = 1, max_count_ = -1;
  std::set<std::string> last_;
};

}  // namespace fovea::ops
