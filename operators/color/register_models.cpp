#include "operators/register.hpp"

namespace fovea {

// Colour models of a tracked person (paper §4.1): NCC rectangle, r–g histogram, backprojection.
void register_color_model_operators(Registry& /*r*/) {}

}  // namespace fovea
