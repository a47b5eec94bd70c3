#include "operators/register.hpp"

namespace fovea {

void register_classify_operators(Registry& /*r*/) {}

}  // namespace fovea
