#include "hw/register.hpp"

#include "hw/sim/camera_node.hpp"

namespace fovea {

void register_hw_nodes(Registry& registry) {
  registry.add<sim::SimCamera>();  // sim.camera
}

}  // namespace fovea
