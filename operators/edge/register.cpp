#include "operators/register.hpp"

namespace fovea {

void register_edge_operators(Registry& /*r*/) {}

}  // namespace fovea
