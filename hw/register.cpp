#include "hw/register.hpp"

#include "hw/base_node.hpp"
#include "hw/laser_node.hpp"
#include "hw/ptu_node.hpp"
#include "hw/sim/camera_node.hpp"

namespace fovea {

void register_hw_nodes(Registry& registry) {
  registry.add<sim::SimCamera>();  // sim.camera
  registry.add<hw::Ptu>();         // hw.ptu
  registry.add<hw::Base>();        // hw.base
  registry.add<hw::Laser>();       // hw.laser
}

}  // namespace fovea
