#pragma once
// flow.gate — passes packets through while open, blocks them while closed.
//
// Inputs:   in  (any, trigger)  packets of any type
// Outputs:  out (any)           the same packets, unchanged and shared (never copied), while open;
//                               empty for the wave while closed, so dependents skip it
// Params:   open (bool, default true, dynamic)
// Events:   none
//
// A behaviour switches a branch of the graph on and off by setting `open`, without rewiring.

#include "engine/node.hpp"

namespace fovea::ops {

class Gate final : public Node {
 public:
  static constexpr In<AnyPacket> kIn{0};
  static constexpr Out<AnyPacket> kOut{0};
  static NodeSpec spec();

  void configure(const Params& p) override { open_ = p.get<bool>("open"); }
  void process(Context& ctx) override;

 private:
  bool open_ = true;
};

}  // namespace fovea::ops
