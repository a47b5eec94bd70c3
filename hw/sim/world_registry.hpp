#pragma once
// How a simulated world reaches the graph's nodes: by name. `fovea sim` loads the scenario, builds
// the World and registers it (as "sim"); sim.* nodes and the sim back-ends of hw.* nodes find it
// with their `world` parameter in configure(). A node whose world is not registered may load one
// itself from its `scenario` parameter (fovea run, tests), registering it for the graph's other
// nodes. Process-wide and thread-safe; the registry holds a reference until unregistered.

#include <filesystem>
#include <memory>
#include <string>

#include "hw/sim/world.hpp"

namespace fovea::sim {

void register_world(const std::string& name, std::shared_ptr<World> world);
void unregister_world(const std::string& name);
std::shared_ptr<World> find_world(const std::string& name);
// The named world, else the scenario file loaded and registered under that name. Throws
// ConfigError with the scenario's diagnostics, or naming what is missing.
std::shared_ptr<World> find_or_load_world(const std::string& name, const std::filesystem::path& scenario);

}  // namespace fovea::sim
