#include "hw/device_params.hpp"

#include "hw/sim/world_registry.hpp"

namespace fovea::hw {

SpecBuilder& sim_backend_params(SpecBuilder& b) {
  return b.text("world", "sim", "sim back-end: name of the registered simulated world (`fovea sim` registers \"sim\")")
      .path("scenario", "", "sim back-end: scenario file to load when no world of that name is registered");
}

std::shared_ptr<sim::World> sim_world(const Params& p) {
  return sim::find_or_load_world(p.get<std::string>("world"), p.get<std::string>("scenario"));
}

void emit_all(Context& ctx, std::vector<DeviceEvent> events) {
  for (auto& e : events) ctx.emit(std::move(e.name), std::move(e.payload));
}

}  // namespace fovea::hw
