#pragma once
// What the device nodes (hw.ptu, hw.base, hw.laser) share: the `backend` choice and the
// parameters of the `sim` back-end, which drives the World that `fovea sim` (or the `scenario`
// parameter) provides.

#include <memory>
#include <string>
#include <vector>

#include "engine/node.hpp"
#include "hw/devices.hpp"
#include "hw/sim/world.hpp"

namespace fovea::hw {

// Adds `world` and `scenario` (the sim back-end's parameters) to a device node's spec.
SpecBuilder& sim_backend_params(SpecBuilder& b);
// The World the parameters name: registered under `world`, else loaded from `scenario`.
std::shared_ptr<sim::World> sim_world(const Params& p);

// Publishes a device's own events (limit hits, protocol errors) from process().
void emit_all(Context& ctx, std::vector<DeviceEvent> events);

}  // namespace fovea::hw
