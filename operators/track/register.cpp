#include "operators/register.hpp"

namespace fovea {

void register_track_operators(Registry& /*r*/) {}

}  // namespace fovea
