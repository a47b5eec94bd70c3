#pragma once
// The `sim` back-ends of the device interfaces: the World's base, PTU and laser. The first
// command to the base or the PTU takes over from the scenario's drive or gaze script.

#include <memory>

#include "hw/devices.hpp"
#include "hw/sim/world.hpp"

namespace fovea::sim {

std::unique_ptr<hw::PtuDevice> make_sim_ptu(std::shared_ptr<World> world);
std::unique_ptr<hw::BaseDevice> make_sim_base(std::shared_ptr<World> world);
std::unique_ptr<hw::LaserDevice> make_sim_laser(std::shared_ptr<World> world);

}  // namespace fovea::sim
