#include "operators/register.hpp"

namespace fovea {

void register_objects_operators(Registry& /*r*/) {}

}  // namespace fovea
