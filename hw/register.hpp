#pragma once
// Registration of the hardware and simulation node types (STYLE §4: an explicit list).

#include "engine/registry.hpp"

namespace fovea {

void register_hw_nodes(Registry& registry);

}  // namespace fovea
