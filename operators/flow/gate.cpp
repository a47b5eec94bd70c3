#include "operators/flow/gate.hpp"

namespace fovea::ops {

NodeSpec Gate::spec() {
  return SpecBuilder("flow.gate", "Passes packets through while open, blocks them while closed.")
      .input(kIn, "in", InputMode::trigger, "packets of any type")
      .output(kOut, "out", "the same packets while open; nothing while closed")
      .flag("open", true, "pass packets through", true);
}

void Gate::process(Context& ctx) {
  const Packet& p = ctx.packet(kIn.index);
  if (open_ && p) ctx.forward(kOut.index, p);
}

}  // namespace fovea::ops
