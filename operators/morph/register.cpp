#include "operators/register.hpp"

namespace fovea {

void register_morph_operators(Registry& r) { (void)r; }

}  // namespace fovea
