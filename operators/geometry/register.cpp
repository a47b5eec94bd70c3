#include "operators/register.hpp"

namespace fovea {

void register_geometry_operators(Registry& /*r*/) {}

}  // namespace fovea
